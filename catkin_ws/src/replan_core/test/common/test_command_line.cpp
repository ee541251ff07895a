// The tools' command-line parser: typed values, defaults, flags, positionals and the errors.
#include <gtest/gtest.h>

#include "replan_core/common/command_line.h"

using namespace replan;

namespace {

struct Args {
  std::string robot = "hrp2c", scene;
  double stride = 0.2;
  int steps = 6;
  int64_t splice_at = -1;
  uint32_t seed = 1;
  bool reference = true, force = false;
  std::vector<double> apex = {0.05, 0.10};
  std::vector<std::string> load;

  CommandLine line() {
    CommandLine cl("tool", "Does things.");
    cl.option("--robot", &robot, "NAME", "robot name")
        .option("--stride", &stride, "M", "stride")
        .option("--steps", &steps, "N", "steps")
        .option("--splice-at", &splice_at, "K", "splice cycle")
        .option("--seed", &seed, "N", "seed")
        .option("--reference", &reference, "true|false", "reference sleeper")
        .option("--apex", &apex, "A,B,..", "apex heights")
        .repeated("--load", &load, "CMD", "load command")
        .flag("--force", &force, "rebuild")
        .positional("SCENE.yaml", &scene, "the scene", false);
    return cl;
  }
};

CommandLine::Result parse(Args* a, std::vector<const char*> argv, std::string* error) {
  argv.insert(argv.begin(), "tool");
  return a->line().parse(static_cast<int>(argv.size()), argv.data(), error);
}

}  // namespace

TEST(CommandLine, KeepsTheDefaultsWithoutArguments) {
  Args a;
  std::string error;
  ASSERT_EQ(parse(&a, {}, &error), CommandLine::Result::kOk);
  EXPECT_EQ(a.robot, "hrp2c");
  EXPECT_EQ(a.stride, 0.2);
  EXPECT_EQ(a.steps, 6);
  EXPECT_FALSE(a.force);
  EXPECT_EQ(a.apex, (std::vector<double>{0.05, 0.10}));
  EXPECT_TRUE(a.scene.empty());
}

TEST(CommandLine, ParsesTypedValuesFlagsAndPositionals) {
  Args a;
  std::string error;
  ASSERT_EQ(parse(&a,
                  {"s.yaml", "--robot", "x", "--stride=-0.15", "--steps", "8", "--splice-at", "300", "--seed", "7",
                   "--reference", "false", "--apex", "0.2,0.25", "--load", "a b", "--load", "c", "--force"},
                  &error),
            CommandLine::Result::kOk)
      << error;
  EXPECT_EQ(a.scene, "s.yaml");
  EXPECT_EQ(a.robot, "x");
  EXPECT_EQ(a.stride, -0.15);
  EXPECT_EQ(a.steps, 8);
  EXPECT_EQ(a.splice_at, 300);
  EXPECT_EQ(a.seed, 7u);
  EXPECT_FALSE(a.reference);
  EXPECT_EQ(a.apex, (std::vector<double>{0.2, 0.25}));
  EXPECT_EQ(a.load, (std::vector<std::string>{"a b", "c"}));
  EXPECT_TRUE(a.force);
}

TEST(CommandLine, SaysWhichOptionsWereGiven) {
  Args a;
  CommandLine cl = a.line();
  const char* argv[] = {"tool", "--steps", "8", "--force"};
  std::string error;
  ASSERT_EQ(cl.parse(4, argv, &error), CommandLine::Result::kOk);
  EXPECT_TRUE(cl.given("--steps"));
  EXPECT_TRUE(cl.given("--force"));
  EXPECT_FALSE(cl.given("--stride"));
}

TEST(CommandLine, RejectsUnknownOptionsMissingAndMalformedValues) {
  std::string error;
  Args a;
  EXPECT_EQ(parse(&a, {"--nope"}, &error), CommandLine::Result::kError);
  EXPECT_NE(error.find("unknown option --nope"), std::string::npos);
  EXPECT_EQ(parse(&a, {"--steps"}, &error), CommandLine::Result::kError);
  EXPECT_NE(error.find("needs a value"), std::string::npos);
  EXPECT_EQ(parse(&a, {"--steps", "8x"}, &error), CommandLine::Result::kError);
  EXPECT_EQ(parse(&a, {"--stride", "fast"}, &error), CommandLine::Result::kError);
  EXPECT_EQ(parse(&a, {"--seed", "-1"}, &error), CommandLine::Result::kError);
  EXPECT_EQ(parse(&a, {"--reference", "yes"}, &error), CommandLine::Result::kError);
  EXPECT_EQ(parse(&a, {"--apex", "0.1,,0.2"}, &error), CommandLine::Result::kError);
  EXPECT_EQ(parse(&a, {"--force=1"}, &error), CommandLine::Result::kError);
  EXPECT_EQ(parse(&a, {"a.yaml", "b.yaml"}, &error), CommandLine::Result::kError);
  EXPECT_NE(error.find("unexpected argument b.yaml"), std::string::npos);
}

TEST(CommandLine, RequiresRequiredPositionalsAndAnswersHelp) {
  std::string scene, error;
  CommandLine cl("tool");
  cl.positional("SCENE.yaml", &scene, "the scene");
  const char* none[] = {"tool"};
  EXPECT_EQ(cl.parse(1, none, &error), CommandLine::Result::kError);
  EXPECT_NE(error.find("SCENE.yaml is required"), std::string::npos);
  const char* help[] = {"tool", "--help"};
  EXPECT_EQ(cl.parse(2, help, &error), CommandLine::Result::kHelp);
}

TEST(CommandLine, UsageListsEveryOptionWithItsDefault) {
  Args a;
  const std::string u = a.line().usage();
  EXPECT_EQ(u.rfind("usage: tool [SCENE.yaml] [options]\nDoes things.\n", 0), 0u) << u;
  EXPECT_NE(u.find("--robot NAME"), std::string::npos);
  EXPECT_NE(u.find("robot name (default hrp2c)"), std::string::npos);
  EXPECT_NE(u.find("apex heights (default 0.05,0.1)"), std::string::npos);
  EXPECT_NE(u.find("--force"), std::string::npos);
  EXPECT_NE(u.find("load command (repeatable)"), std::string::npos);
  CommandLine own("tool");
  int n = 2;
  own.option("--n", &n, "N", "count (default the number of cores)");
  EXPECT_EQ(own.usage().find("(default 2)"), std::string::npos) << own.usage();
}
