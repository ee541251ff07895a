#include "replan_core/scenario/scenario.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>
#include <stdexcept>

namespace replan {
namespace {

/// Thrown inside the parser only; loadScenario() turns it into a status and a message.
struct ScenarioError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class Parser {
 public:
  explicit Parser(std::string file) : file_(std::move(file)) {
    const auto pos = file_.find_last_of('/');
    dir_ = pos == std::string::npos ? std::string(".") : file_.substr(0, pos);
  }

  [[noreturn]] void fail(const YAML::Node& node, const std::string& key, const std::string& what) const {
    const YAML::Mark m = node.Mark();
    const int line = m.line >= 0 ? m.line + 1 : 0;
    throw ScenarioError(file_ + ":" + std::to_string(line) + ": '" + key + "': " + what);
  }

  void allowKeys(const YAML::Node& map, const std::set<std::string>& allowed, const std::string& context) const {
    if (!map.IsMap()) fail(map, context, "must be a map");
    for (const auto& kv : map) {
      const std::string key = kv.first.as<std::string>();
      if (!allowed.count(key)) fail(kv.first, join(context, key), "unknown key");
    }
  }

  static std::string join(const std::string& context, const std::string& key) {
    return context.empty() ? key : context + "." + key;
  }

  double number(const YAML::Node& parent, const std::string& key, const std::string& context, double fallback,
                bool required, double lo = -1e9, double hi = 1e9) const {
    const YAML::Node n = parent[key];
    const std::string full = join(context, key);
    if (!n) {
      if (required) fail(parent, full, "missing");
      return fallback;
    }
    if (!n.IsScalar()) fail(n, full, "must be a number");
    double v;
    try {
      v = n.as<double>();
    } catch (const YAML::Exception&) {
      fail(n, full, "'" + n.as<std::string>() + "' is not a number");
    }
    if (!std::isfinite(v)) fail(n, full, "must be finite, got " + n.as<std::string>());
    if (v < lo || v > hi) fail(n, full, "value " + n.as<std::string>() + " outside [" + fmt(lo) + ", " + fmt(hi) + "]");
    return v;
  }

  std::string string(const YAML::Node& parent, const std::string& key, const std::string& context, bool required,
                     const std::string& fallback = "") const {
    const YAML::Node n = parent[key];
    if (!n) {
      if (required) fail(parent, join(context, key), "missing");
      return fallback;
    }
    if (!n.IsScalar() || n.as<std::string>().empty()) fail(n, join(context, key), "must be a non-empty string");
    return n.as<std::string>();
  }

  Pose2D pose2d(const YAML::Node& parent, const std::string& key) const {
    const YAML::Node n = parent[key];
    if (!n) fail(parent, key, "missing");
    allowKeys(n, {"x", "y", "yaw"}, key);
    return {number(n, "x", key, 0.0, true), number(n, "y", key, 0.0, true),
            wrapAngle(number(n, "yaw", key, 0.0, false, -10.0, 10.0))};
  }

  /// Reads x y z roll pitch yaw; missing fields take `inherit`'s values.
  ScenarioPose pose3d(const YAML::Node& n, const std::string& context, const ScenarioPose& inherit,
                      const std::set<std::string>& extra_keys = {}) const {
    std::set<std::string> keys = {"x", "y", "z", "roll", "pitch", "yaw"};
    keys.insert(extra_keys.begin(), extra_keys.end());
    allowKeys(n, keys, context);
    ScenarioPose p;
    p.position = Eigen::Vector3d(number(n, "x", context, inherit.position.x(), false),
                                 number(n, "y", context, inherit.position.y(), false),
                                 number(n, "z", context, inherit.position.z(), false));
    p.rpy = Eigen::Vector3d(number(n, "roll", context, inherit.rpy.x(), false, -10.0, 10.0),
                            number(n, "pitch", context, inherit.rpy.y(), false, -10.0, 10.0),
                            number(n, "yaw", context, inherit.rpy.z(), false, -10.0, 10.0));
    return p;
  }

  ScenarioObstacle obstacle(const YAML::Node& n, size_t index) const {
    const std::string ctx = "obstacles[" + std::to_string(index) + "]";
    allowKeys(n, {"id", "shape", "size", "pose", "trajectory", "swing", "file", "scale"}, ctx);
    ScenarioObstacle o;
    o.id = string(n, "id", ctx, true);
    const std::string c = "obstacles." + o.id;
    const std::string shape = string(n, "shape", c, true);
    size_t expected = 0;
    if (shape == "box") {
      o.shape = ScenarioObstacle::Shape::kBox;
      expected = 3;
    } else if (shape == "cylinder") {
      o.shape = ScenarioObstacle::Shape::kCylinder;
      expected = 2;
    } else if (shape == "sphere") {
      o.shape = ScenarioObstacle::Shape::kSphere;
      expected = 1;
    } else if (shape == "mesh") {
      o.shape = ScenarioObstacle::Shape::kMesh;
    } else {
      fail(n["shape"], c + ".shape", "'" + shape + "' is not one of box, cylinder, sphere, mesh");
    }
    if (o.shape == ScenarioObstacle::Shape::kMesh) {
      if (n["size"]) fail(n["size"], c + ".size", "a mesh takes 'file' and 'scale', not 'size'");
      const std::string file = string(n, "file", c, true);
      o.mesh_file = file[0] == '/' ? file : dir_ + "/" + file;
      if (!std::ifstream(o.mesh_file)) fail(n["file"], c + ".file", "mesh '" + o.mesh_file + "' not found");
      o.scale = number(n, "scale", c, 1.0, false, 1e-6, 1e6);
    } else {
      if (n["file"] || n["scale"]) fail(n["file"] ? n["file"] : n["scale"], c, "'file'/'scale' are for meshes only");
      const YAML::Node size = n["size"];
      if (!size) fail(n, c + ".size", "missing");
      if (!size.IsSequence() || size.size() != expected)
        fail(size, c + ".size", shape + " needs " + std::to_string(expected) + " values");
      for (size_t i = 0; i < size.size(); ++i) {
        double v;
        try {
          v = size[i].as<double>();
        } catch (const YAML::Exception&) {
          fail(size[i], c + ".size", "'" + size[i].as<std::string>() + "' is not a number");
        }
        if (!std::isfinite(v) || v <= 0.0 || v > 100.0)
          fail(size[i], c + ".size", "each value must be finite, positive and at most 100 m");
        o.size.push_back(v);
      }
    }
    if (!n["pose"]) fail(n, c + ".pose", "missing");
    o.pose = pose3d(n["pose"], c + ".pose", ScenarioPose());
    if (const YAML::Node traj = n["trajectory"]) {
      if (!traj.IsSequence() || traj.size() == 0) fail(traj, c + ".trajectory", "must be a non-empty list");
      ScenarioPose previous = o.pose;
      double previous_t = -1.0;
      for (size_t i = 0; i < traj.size(); ++i) {
        const std::string wc = c + ".trajectory[" + std::to_string(i) + "]";
        ObstacleWaypoint w;
        w.t = number(traj[i], "t", wc, 0.0, true, 0.0, 1e6);
        if (w.t <= previous_t) fail(traj[i], wc + ".t", "times must increase strictly");
        w.pose = pose3d(traj[i], wc, previous, {"t"});
        previous = w.pose;
        previous_t = w.t;
        o.trajectory.push_back(w);
      }
    }
    if (const YAML::Node swing = n["swing"]) {
      if (n["trajectory"]) fail(swing, c + ".swing", "an obstacle takes 'trajectory' or 'swing', not both");
      o.swing = obstacleSwing(swing, c + ".swing");
    }
    return o;
  }

  ObstacleSwing obstacleSwing(const YAML::Node& n, const std::string& c) const {
    allowKeys(n, {"pivot", "axis_yaw", "amplitude", "period", "phase", "start", "damping"}, c);
    ObstacleSwing s;
    const YAML::Node pivot = n["pivot"];
    if (!pivot) fail(n, c + ".pivot", "missing");
    allowKeys(pivot, {"x", "y", "z"}, c + ".pivot");
    s.pivot = Eigen::Vector3d(number(pivot, "x", c + ".pivot", 0.0, true), number(pivot, "y", c + ".pivot", 0.0, true),
                              number(pivot, "z", c + ".pivot", 0.0, true));
    s.axis_yaw = number(n, "axis_yaw", c, 0.0, false, -10.0, 10.0);
    s.amplitude = number(n, "amplitude", c, 0.0, true, 1e-3, 0.5 * M_PI);
    s.period = number(n, "period", c, 2.0, true, 0.1, 1e4);
    s.phase = number(n, "phase", c, 0.0, false, -10.0, 10.0);
    s.start = number(n, "start", c, 0.0, false, 0.0, 1e6);
    s.damping = number(n, "damping", c, 0.0, false, 0.1, 1e6);  // absent: undamped
    return s;
  }

  FloorZoneSpec floorZone(const YAML::Node& n, size_t index) const {
    const std::string ctx = "floor_zones[" + std::to_string(index) + "]";
    allowKeys(n, {"id", "polygon"}, ctx);
    FloorZoneSpec z;
    z.id = string(n, "id", ctx, true);
    const std::string c = "floor_zones." + z.id + ".polygon";
    const YAML::Node poly = n["polygon"];
    if (!poly) fail(n, c, "missing");
    if (!poly.IsSequence() || poly.size() < 3) fail(poly, c, "needs at least 3 [x, y] vertices");
    for (const auto& v : poly) {
      if (!v.IsSequence() || v.size() != 2) fail(v, c, "each vertex is [x, y]");
      Eigen::Vector2d p;
      for (int k = 0; k < 2; ++k) {
        try {
          p[k] = v[k].as<double>();
        } catch (const YAML::Exception&) {
          fail(v, c, "vertex coordinates must be numbers");
        }
        if (!std::isfinite(p[k])) fail(v, c, "vertex coordinates must be finite");
      }
      z.polygon.push_back(p);
    }
    double area2 = 0.0;
    for (size_t i = 0; i < z.polygon.size(); ++i) {
      const Eigen::Vector2d& a = z.polygon[i];
      const Eigen::Vector2d& b = z.polygon[(i + 1) % z.polygon.size()];
      area2 += a.x() * b.y() - b.x() * a.y();
    }
    if (std::abs(area2) < 1e-8) fail(poly, c, "polygon has zero area");
    return z;
  }

  Scenario parse(const YAML::Node& root) const {
    allowKeys(root,
              {"name", "robot", "start", "goal", "goal_tolerance", "time_limit", "obstacles", "floor_zones",
               "goal_changes", "sensors"},
              "");
    Scenario s;
    s.source_path = file_;
    s.name = string(root, "name", "", true);
    s.robot = string(root, "robot", "", false, "hrp2c");
    s.start = pose2d(root, "start");
    s.goal = pose2d(root, "goal");
    if (const YAML::Node tol = root["goal_tolerance"]) {
      allowKeys(tol, {"xy", "yaw"}, "goal_tolerance");
      s.goal_tolerance_xy = number(tol, "xy", "goal_tolerance", 0.10, false, 1e-3, 10.0);
      s.goal_tolerance_yaw = number(tol, "yaw", "goal_tolerance", 0.15, false, 1e-3, M_PI);
    }
    s.time_limit = number(root, "time_limit", "", 120.0, false, 0.1, 1e5);
    std::set<std::string> ids;
    if (const YAML::Node obstacles = root["obstacles"]) {
      if (!obstacles.IsSequence()) fail(obstacles, "obstacles", "must be a list");
      for (size_t i = 0; i < obstacles.size(); ++i) {
        ScenarioObstacle o = obstacle(obstacles[i], i);
        if (!ids.insert(o.id).second) fail(obstacles[i]["id"], "obstacles.id", "duplicate id '" + o.id + "'");
        s.obstacles.push_back(std::move(o));
      }
    }
    if (const YAML::Node zones = root["floor_zones"]) {
      if (!zones.IsSequence()) fail(zones, "floor_zones", "must be a list");
      for (size_t i = 0; i < zones.size(); ++i) {
        FloorZoneSpec z = floorZone(zones[i], i);
        if (!ids.insert(z.id).second) fail(zones[i]["id"], "floor_zones.id", "duplicate id '" + z.id + "'");
        s.floor_zones.push_back(std::move(z));
      }
    }
    if (const YAML::Node changes = root["goal_changes"]) {
      if (!changes.IsSequence()) fail(changes, "goal_changes", "must be a list");
      double previous_t = -1.0;
      for (size_t i = 0; i < changes.size(); ++i) {
        const std::string c = "goal_changes[" + std::to_string(i) + "]";
        allowKeys(changes[i], {"t", "x", "y", "yaw"}, c);
        GoalChange g;
        g.t = number(changes[i], "t", c, 0.0, true, 0.0, 1e6);
        if (g.t <= previous_t) fail(changes[i], c + ".t", "times must increase strictly");
        previous_t = g.t;
        g.goal = Pose2D(number(changes[i], "x", c, 0.0, true), number(changes[i], "y", c, 0.0, true),
                        wrapAngle(number(changes[i], "yaw", c, 0.0, false, -10.0, 10.0)));
        s.goal_changes.push_back(g);
      }
    }
    if (const YAML::Node sensors = root["sensors"]) {
      allowKeys(sensors, {"motion_capture", "depth_camera"}, "sensors");
      s.sensors.motion_capture = boolean(sensors, "motion_capture", "sensors", true);
      s.sensors.depth_camera = boolean(sensors, "depth_camera", "sensors", false);
    }
    return s;
  }

 private:
  bool boolean(const YAML::Node& parent, const std::string& key, const std::string& context, bool fallback) const {
    const YAML::Node n = parent[key];
    if (!n) return fallback;
    try {
      return n.as<bool>();
    } catch (const YAML::Exception&) {
      fail(n, join(context, key), "must be true or false");
    }
  }

  static std::string fmt(double v) {
    char buf[32];
    std::snprintf(buf, sizeof(buf), "%g", v);
    return buf;
  }

  std::string file_;
  std::string dir_;
};

}  // namespace

Eigen::Isometry3d ScenarioPose::toIsometry() const {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = position;
  t.linear() =
      (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
       Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
          .toRotationMatrix();
  return t;
}

double ObstacleSwing::angleAt(double t) const {
  const double since = std::max(t, start) - start;
  const double decay = damping > 0.0 ? std::exp(-since / damping) : 1.0;
  return amplitude * decay * std::sin(2.0 * M_PI * since / period + phase);
}

Eigen::Isometry3d ObstacleSwing::turned(const Eigen::Isometry3d& rest, double angle) const {
  const Eigen::Vector3d axis(std::cos(axis_yaw), std::sin(axis_yaw), 0.0);
  Eigen::Isometry3d about = Eigen::Isometry3d::Identity();
  about.linear() = Eigen::AngleAxisd(angle, axis).toRotationMatrix();
  about.translation() = pivot - about.linear() * pivot;
  return about * rest;
}

Eigen::Isometry3d ScenarioObstacle::poseAt(double t) const {
  if (swing) return swing->turned(pose.toIsometry(), swing->angleAt(t));
  if (trajectory.empty() || t <= 0.0) return pose.toIsometry();
  double t0 = 0.0;
  ScenarioPose p0 = pose;
  for (const ObstacleWaypoint& w : trajectory) {
    if (t < w.t) {
      const double a = (t - t0) / (w.t - t0);
      const Eigen::Isometry3d i0 = p0.toIsometry(), i1 = w.pose.toIsometry();
      Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
      out.translation() = (1.0 - a) * i0.translation() + a * i1.translation();
      out.linear() = Eigen::Quaterniond(i0.linear()).slerp(a, Eigen::Quaterniond(i1.linear())).toRotationMatrix();
      return out;
    }
    t0 = w.t;
    p0 = w.pose;
  }
  return trajectory.back().pose.toIsometry();
}

Pose2D Scenario::goalAt(double t) const {
  Pose2D g = goal;
  for (const GoalChange& c : goal_changes)
    if (c.t <= t) g = c.goal;
  return g;
}

const char* toString(ScenarioStatus s) {
  switch (s) {
    case ScenarioStatus::kOk:
      return "ok";
    case ScenarioStatus::kFileNotFound:
      return "file not found";
    case ScenarioStatus::kParseError:
      return "YAML syntax error";
    case ScenarioStatus::kInvalid:
      return "invalid scenario";
  }
  return "?";
}

ScenarioStatus loadScenario(const std::string& path, Scenario* scenario, std::string* error) {
  std::string dummy;
  if (!error) error = &dummy;
  if (!std::ifstream(path)) {
    *error = path + ": cannot open scenario file";
    return ScenarioStatus::kFileNotFound;
  }
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    *error = path + ":" + std::to_string(e.mark.line + 1) + ": YAML syntax error: " + e.msg;
    return ScenarioStatus::kParseError;
  }
  try {
    Scenario parsed = Parser(path).parse(root);
    *scenario = std::move(parsed);
  } catch (const ScenarioError& e) {
    *error = e.what();
    return ScenarioStatus::kInvalid;
  } catch (const YAML::Exception& e) {
    *error = path + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg;
    return ScenarioStatus::kInvalid;
  }
  return ScenarioStatus::kOk;
}

}  // namespace replan
