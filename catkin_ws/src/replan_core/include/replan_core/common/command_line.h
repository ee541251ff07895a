/// @file
/// The command-line parser of the tools and benchmarks: declared options with help text and typed values. An
/// unknown option, a missing or malformed value, or a missing positional argument is an error shown with the usage.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace replan {

/// Options are declared with a target that holds the default (shown in the usage) and receives the parsed value.
/// `--name value` and `--name=value` are both accepted; `-h` and `--help` ask for the usage.
class CommandLine {
 public:
  /// `program` heads the usage line; `summary` (optional) follows it.
  explicit CommandLine(std::string program, std::string summary = "");

  CommandLine& option(const std::string& name, std::string* target, const std::string& meta, const std::string& help);
  CommandLine& option(const std::string& name, double* target, const std::string& meta, const std::string& help);
  CommandLine& option(const std::string& name, int* target, const std::string& meta, const std::string& help);
  CommandLine& option(const std::string& name, int64_t* target, const std::string& meta, const std::string& help);
  CommandLine& option(const std::string& name, uint32_t* target, const std::string& meta, const std::string& help);
  /// A value `true` or `false`.
  CommandLine& option(const std::string& name, bool* target, const std::string& meta, const std::string& help);
  /// Comma-separated numbers; the given list replaces the default.
  CommandLine& option(const std::string& name, std::vector<double>* target, const std::string& meta,
                      const std::string& help);
  /// Repeatable: each occurrence appends its value.
  CommandLine& repeated(const std::string& name, std::vector<std::string>* target, const std::string& meta,
                        const std::string& help);
  /// No value: present sets *target to true.
  CommandLine& flag(const std::string& name, bool* target, const std::string& help);
  /// A positional argument, in declaration order; `required` ones must be given.
  CommandLine& positional(const std::string& meta, std::string* target, const std::string& help, bool required = true);
  CommandLine& positional(const std::string& meta, double* target, const std::string& help, bool required = true);

  enum class Result { kOk, kHelp, kError };
  /// Parses argv[1 ..]; on kError, *error says why.
  Result parse(int argc, const char* const* argv, std::string* error);
  /// Was option `name` given in the last parse()?
  bool given(const std::string& name) const;
  /// The usage line and one line per option with its help and default (unless the help says its own default).
  std::string usage() const;

  /// parse(), then: on help prints the usage to stdout and returns 0; on an error prints "program: why" and the
  /// usage to stderr and returns `error_status`; otherwise returns -1 (go on).
  int run(int argc, const char* const* argv, int error_status = 2);
  /// Prints "program: why" and the usage to stderr and returns `error_status`: for checks after parsing.
  int fail(const std::string& why, int error_status = 2) const;

 private:
  struct Option {
    std::string name, meta, help, default_text;
    bool takes_value = true;
    std::function<bool(const std::string&)> set;  ///< false: malformed value
  };
  struct Positional {
    std::string meta, help;
    bool required = true;
    std::function<bool(const std::string&)> set;  ///< false: malformed value
  };
  CommandLine& add(Option o);
  const Option* find(const std::string& name) const;

  std::string program_, summary_;
  std::vector<Option> options_;
  std::vector<Positional> positionals_;
  std::vector<std::string> given_;
};

}  // namespace replan
