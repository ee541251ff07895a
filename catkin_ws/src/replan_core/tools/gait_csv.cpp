// replan_gait_csv: generates a walk with the walking pattern generator and writes it as CSV, for plotting
// (scripts/plot_gait.py) and inspection.
//
//   replan_gait_csv [--robot hrp2c] [--steps 6] [--stride 0.2] [--lateral 0] [--turn 0] [--apex 0.05]
//                   [--first auto|left|right] [--footsteps FILE] [--splice-at K --splice-stride S] --out walk.csv
//
// Writes walk.csv (one row per 5 ms sample) and walk_footsteps.csv (the stance and the steps, with the sole size).
// A footstep file has one step per line: `left|right x y yaw [apex]` (m, rad), '#' comments; the walk starts
// standing at the origin.
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

#include "replan_core/common/command_line.h"
#include "replan_core/gait/footstep_pattern.h"
#include "replan_core/gait/multibody_zmp.h"
#include "replan_core/gait/walk_timeline.h"
#include "replan_core/gait/walking_pattern_generator.h"

using namespace replan;

namespace {

bool readFootsteps(const std::string& path, std::vector<Footstep>* steps, std::string* error) {
  std::ifstream in(path);
  if (!in) {
    *error = "cannot open footstep file '" + path + "'";
    return false;
  }
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    const auto hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    std::istringstream ls(line);
    std::string side;
    if (!(ls >> side)) continue;
    Footstep f;
    if (side != "left" && side != "right") {
      *error = path + ":" + std::to_string(n) + ": side must be left or right";
      return false;
    }
    f.side = side == "left" ? Side::kLeft : Side::kRight;
    f.apex_height = 0.0;
    if (!(ls >> f.pose.x >> f.pose.y >> f.pose.yaw)) {
      *error = path + ":" + std::to_string(n) + ": expected `side x y yaw [apex]`";
      return false;
    }
    ls >> f.apex_height;
    steps->push_back(f);
  }
  return true;
}

// The summary line: the checks, the timing and the stance-leg effort peak, as JSON.
void printSummary(const WalkingPatternGenerator& gen, const LowerBodyTrajectory& traj, const StanceEffortPeak& effort,
                  const std::string& out_path, const std::string& fs_path) {
  const Robot& robot = *gen.sharedRobot();
  const GaitChecks& c = traj.checks;
  std::printf(
      "{\"robot\": \"%s\", \"samples\": %zu, \"steps\": %zu, \"duration_s\": %.3f, \"checks\": {\"min_zmp_margin\": "
      "%.4f, \"min_cart_table_zmp_margin\": %.4f, \"joint_limit_violations\": %d, \"max_joint_speed_ratio\": %.3f, "
      "\"max_ik_residual\": %.3g, "
      "\"max_multibody_zmp_deviation\": %.4f, \"min_multibody_zmp_margin\": %.4f, \"max_com_tracking_error\": %.5f, "
      "\"rest_blend_correction\": %.3g}, "
      "\"timing_s\": {\"single_support\": %.3f, \"double_support\": %.3f}, "
      "\"stance_effort\": {\"ratio\": %.3f, \"torque_nm\": %.1f, \"joint\": \"%s\", \"t_s\": %.3f}, "
      "\"csv\": \"%s\", \"footsteps\": \"%s\"}\n",
      robot.config.name.c_str(), traj.samples.size(), traj.timing.size(), traj.samples.size() * traj.dt,
      c.min_zmp_margin, c.min_cart_table_zmp_margin, c.joint_limit_violations, c.max_joint_speed_ratio,
      c.max_ik_residual, c.max_multibody_zmp_deviation, c.min_multibody_zmp_margin, c.max_com_tracking_error,
      c.rest_blend_correction, gen.parameters().single_support, gen.parameters().double_support, effort.ratio,
      effort.torque, effort.joint >= 0 ? robot.legs[effort.side].jointNames()[effort.joint].c_str() : "",
      static_cast<double>(effort.cycle) * traj.dt, out_path.c_str(), fs_path.c_str());
}

}  // namespace

int main(int argc, char** argv) {
  std::string robot_name = "hrp2c", out_path, footstep_file, first = "auto";
  RegularWalk walk;
  int64_t splice_at = -1;
  double splice_stride = 0.1;
  CommandLine cl("replan_gait_csv", "Writes the lower-body trajectory of a walk as CSV (and its footsteps).");
  cl.option("--robot", &robot_name, "NAME|PATH", "robot name or robot config file")
      .option("--steps", &walk.steps, "N", "steps of the regular walk")
      .option("--stride", &walk.stride, "M", "forward stride")
      .option("--lateral", &walk.lateral, "M", "sideways stride")
      .option("--turn", &walk.turn, "RAD", "turn per step")
      .option("--apex", &walk.apex_height, "M", "swing apex height (0: the gait's default)")
      .option("--first", &first, "auto|left|right", "first swing foot")
      .option("--footsteps", &footstep_file, "FILE", "footsteps `side x y yaw [apex]` per line, instead of a walk")
      .option("--splice-at", &splice_at, "K", "splice the walk at cycle K (-1: none)")
      .option("--splice-stride", &splice_stride, "M", "stride of the spliced walk")
      .option("--out", &out_path, "FILE.csv", "output CSV (required)");
  if (const int status = cl.run(argc, argv); status >= 0) return status;
  if (out_path.empty()) return cl.fail("--out is required");
  if (walk.steps < 1) return cl.fail("--steps must be >= 1");
  walk.first = first == "left" ? RegularWalk::First::kLeft
                               : (first == "right" ? RegularWalk::First::kRight : RegularWalk::First::kAuto);

  std::string error;
  const auto generator = loadWalkingPatternGenerator(robot_name, &error);
  if (!generator) {
    std::fprintf(stderr, "robot '%s': %s\n", robot_name.c_str(), error.c_str());
    return 1;
  }
  const WalkingPatternGenerator& gen = *generator;
  const std::shared_ptr<const Robot>& robot = gen.sharedRobot();
  const WalkState start = gen.standingState(Pose2D());
  std::vector<Footstep> steps;
  if (!footstep_file.empty()) {
    if (!readFootsteps(footstep_file, &steps, &error)) {
      std::fprintf(stderr, "%s\n", error.c_str());
      return 1;
    }
  } else {
    steps = regularWalk(Pose2D(), robot->config.feet_separation, walk);
  }
  LowerBodyTrajectory traj;
  GaitStatus status = gen.generate(start, steps, 0, &traj, &error);
  if (status != GaitStatus::kOk) {
    std::fprintf(stderr, "generate: %s: %s\n", toString(status), error.c_str());
    return 1;
  }
  if (splice_at >= 0) {
    // Replace everything after k0 with a walk of the same kind at another stride, from the kept feet on.
    LowerBodyTrajectory spliced;
    const SpliceStance stance = spliceStance(traj, splice_at);
    RegularWalk more = walk;
    more.stride = splice_stride;
    if (stance.kept_steps > 0)
      more.first = stance.next == Side::kLeft ? RegularWalk::First::kLeft : RegularWalk::First::kRight;
    status =
        gen.splice(traj, splice_at, regularWalk(stance.centre, robot->config.feet_separation, more), &spliced, &error);
    if (status != GaitStatus::kOk) {
      std::fprintf(stderr, "splice: %s: %s\n", toString(status), error.c_str());
      return 1;
    }
    // Written as one timeline: the original before k0, the splice from k0 on.
    traj.samples.resize(static_cast<size_t>(splice_at - traj.start_index));
    traj.samples.insert(traj.samples.end(), spliced.samples.begin(), spliced.samples.end());
    traj.footsteps = spliced.footsteps;
    traj.timing = spliced.timing;
    traj.checks = spliced.checks;
  }

  LinkMasses masses;
  masses.build(*robot, &error);
  const std::vector<Eigen::Vector2d> mb = multibodyZmp(masses, traj);
  const StanceEffortPeak effort = stanceEffortPeak(masses, *robot, traj);
  const double zc_g = gen.comHeight() / 9.81;
  std::ofstream csv(out_path);
  if (!csv) {
    std::fprintf(stderr, "cannot write %s\n", out_path.c_str());
    return 1;
  }
  csv << "k,t,support,step_index,com_x,com_y,com_z,com_vx,com_vy,com_ax,com_ay,zmp_ref_x,zmp_ref_y,zmp_cart_x,"
         "zmp_cart_y,zmp_multibody_x,zmp_multibody_y,wb_com_x,wb_com_y,lf_x,lf_y,lf_z,lf_yaw,rf_x,rf_y,rf_z,rf_yaw,"
         "base_x,base_y,base_z,base_yaw";
  for (const auto& name : robot->legJointNames()) csv << "," << name;
  csv << "\n";
  std::vector<Eigen::Vector3d> coms(masses.size());
  char buf[64];
  auto put = [&](double v) {
    std::snprintf(buf, sizeof(buf), ",%.9g", v);
    csv << buf;
  };
  for (size_t i = 0; i < traj.samples.size(); ++i) {
    const LowerBodySample& s = traj.samples[i];
    const int64_t k = traj.start_index + static_cast<int64_t>(i);
    csv << k;
    put(k * traj.dt);
    csv << "," << static_cast<int>(s.support) << "," << s.step_index;
    for (double v : {s.com.x(), s.com.y(), s.com.z(), s.com_velocity.x(), s.com_velocity.y(), s.com_acceleration.x(),
                     s.com_acceleration.y(), s.zmp.x(), s.zmp.y(), s.com.x() - zc_g * s.com_acceleration.x(),
                     s.com.y() - zc_g * s.com_acceleration.y(), mb[i].x(), mb[i].y()})
      put(v);
    masses.linkComs(s.base, Eigen::Map<const Vector6d>(s.q.data()), Eigen::Map<const Vector6d>(s.q.data() + 6),
                    coms.data());
    const Eigen::Vector3d wb = masses.centerOfMass(coms.data());
    put(wb.x());
    put(wb.y());
    for (const Eigen::Isometry3d& t : {s.feet[0], s.feet[1], s.base}) {
      put(t.translation().x());
      put(t.translation().y());
      put(t.translation().z());
      put(std::atan2(t.linear()(1, 0), t.linear()(0, 0)));
    }
    for (double q : s.q) put(q);
    csv << "\n";
  }
  std::string fs_path = out_path;
  const auto dot = fs_path.rfind(".csv");
  fs_path = (dot == std::string::npos ? fs_path : fs_path.substr(0, dot)) + "_footsteps.csv";
  std::ofstream fs(fs_path);
  fs << "# robot " << robot->config.name << " sole_length " << robot->config.sole_length << " sole_width "
     << robot->config.sole_width << "\n";
  fs << "index,side,x,y,yaw,apex,double_support_begin,swing_begin,swing_end\n";
  for (size_t i = 0; i < traj.footsteps.size(); ++i) {
    const Footstep& f = traj.footsteps[i];
    fs << i << "," << sideName(f.side) << "," << f.pose.x << "," << f.pose.y << "," << f.pose.yaw << ","
       << f.apex_height;
    if (i >= 2) {
      const StepTiming& t = traj.timing[i - 2];
      fs << "," << t.double_support_begin << "," << t.swing_begin << "," << t.swing_end;
    } else {
      fs << ",,,";
    }
    fs << "\n";
  }
  printSummary(gen, traj, effort, out_path, fs_path);
  return 0;
}
