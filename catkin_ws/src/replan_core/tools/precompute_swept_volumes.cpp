// Precomputes (or loads from the cache) the swept volumes of a robot's dense action set and prints a JSON
// summary. Usage: replan_precompute_swept_volumes [--robot hrp2c] [--cache DIR] [--threads N] [--force]
// [--upper-body-margin M] [--fine-piece-travel M]
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>

#include "replan_core/common/command_line.h"
#include "replan_core/common/json.h"
#include "replan_core/common/logger.h"
#include "replan_core/swept_volume/swept_volume_builder.h"

using namespace replan;

int main(int argc, char** argv) {
  std::string robot_name = "hrp2c", cache = defaultSweptVolumeCacheDir();
  SweptVolumeParameters params;
  bool force = false;
  CommandLine cl("replan_precompute_swept_volumes",
                 "Precomputes (or loads from the cache) the swept volumes of a robot's action set; prints JSON.");
  cl.option("--robot", &robot_name, "NAME", "robot name")
      .option("--cache", &cache, "DIR", "swept-volume cache folder")
      .option("--threads", &params.threads, "N", "build threads")
      .option("--upper-body-margin", &params.upper_body_margin, "M", "margin of the upper-body links (m)")
      .option("--fine-piece-travel", &params.fine_piece_travel, "M", "piece travel of the fine volumes (m; 0: none)")
      .flag("--force", &force, "rebuild even when the cache holds the set");
  if (const int status = cl.run(argc, argv); status >= 0) return status;
  std::string error;
  auto robot = loadRobotShared(robot_name, &error);
  if (!robot) {
    std::fprintf(stderr, "robot: %s\n", error.c_str());
    return 1;
  }
  GaitParameters gait;
  if (!GaitParameters::forRobot(*robot, &gait, &error)) {
    std::fprintf(stderr, "gait parameters: %s\n", error.c_str());
    return 1;
  }
  auto bodies = std::make_shared<RobotBodies>();
  if (!RobotBodies::fromRobot(robot, bodies.get(), &error)) {
    std::fprintf(stderr, "bodies: %s\n", error.c_str());
    return 1;
  }
  auto generator = std::make_shared<WalkingPatternGenerator>(robot, gait);
  const ActionSetParameters action_params = ActionSetParameters::forRobot(robot->config);
  if (force && std::filesystem::is_directory(cache)) {  // nothing to remove from a cache not created yet
    const uint64_t hash = sweptVolumeContentHash(*robot, gait, action_params, params);
    for (const auto& e :
         std::filesystem::directory_iterator(cache, std::filesystem::directory_options::skip_permission_denied)) {
      char tag[32];
      std::snprintf(tag, sizeof(tag), "%016llx", static_cast<unsigned long long>(hash));
      if (e.path().filename().string().find(tag) != std::string::npos) std::filesystem::remove(e.path());
    }
  }
  SweptVolumeSet set;
  BuildReport report;
  const auto t0 = std::chrono::steady_clock::now();
  const SweptVolumeStatus st = loadOrBuildSweptVolumes(bodies, gait, action_params, motionSourceFor(generator), params,
                                                       cache, nullptr, &set, &report, &error);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (st != SweptVolumeStatus::kOk) {
    std::fprintf(stderr, "swept volumes: %s: %s\n", toString(st), error.c_str());
    return 1;
  }
  std::printf(
      "{\"robot\": \"%s\", \"content_hash\": \"%016llx\", \"built\": %s, \"wall_s\": %.2f, \"threads\": %d,\n"
      " \"candidate_actions\": %zu, \"actions\": %zu, \"landing_poses\": %zu, \"apex_levels\": %zu,\n"
      " \"gait_runs\": %zu, \"gait_failures\": %zu, \"pieces\": %zu, \"nodes\": %zu, \"memory_mb\": %.2f,\n"
      " \"margin_m\": %.4f, \"sampling_allowance_m\": %.5f, \"range_fit\": %s}\n",
      robot->config.name.c_str(), static_cast<unsigned long long>(set.contentHash()),
      report.gait_runs > 0 ? "true" : "false", wall, report.threads, report.candidate_actions, set.actions().size(),
      set.actions().poses().size(), set.actions().apexLevels().size(), report.gait_runs, report.gait_failures,
      set.pieces().size(), set.nodes().size(), set.memoryUsage() / 1e6, params.margin, report.sampling_allowance,
      jsonString(report.range_fit).c_str());
  return 0;
}
