#include "replan_core/model/robot_config.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <set>

#ifndef REPLAN_DESCRIPTION_DIR
#define REPLAN_DESCRIPTION_DIR ""
#endif

namespace replan {
namespace {

std::string where(const std::string& file, const YAML::Node& node, const std::string& key) {
  const YAML::Mark m = node.Mark();
  return file + ":" + std::to_string(m.line + 1) + ": '" + key + "'";
}

std::string dirname(const std::string& path) {
  const auto pos = path.find_last_of('/');
  return pos == std::string::npos ? std::string(".") : path.substr(0, pos);
}

bool checkKeys(const std::string& file, const YAML::Node& map, const std::set<std::string>& allowed,
               const std::string& context, std::string* error) {
  if (!map.IsMap()) {
    *error = where(file, map, context) + " must be a map";
    return false;
  }
  for (const auto& kv : map) {
    const std::string key = kv.first.as<std::string>();
    if (!allowed.count(key)) {
      *error = where(file, kv.first, context.empty() ? key : context + "." + key) + ": unknown key";
      return false;
    }
  }
  return true;
}

// `context` is the dotted path of `parent`, so that errors name the full key ("sole.length").
bool readDouble(const std::string& file, const YAML::Node& parent, const std::string& context, const std::string& key,
                double lo, double hi, double* out, std::string* error) {
  const YAML::Node n = parent[key];
  const std::string full = context.empty() ? key : context + "." + key;
  if (!n) {
    *error = where(file, parent, full) + ": missing";
    return false;
  }
  double v;
  try {
    v = n.as<double>();
  } catch (const YAML::Exception&) {
    *error = where(file, n, full) + ": not a number";
    return false;
  }
  if (!std::isfinite(v) || v < lo || v > hi) {
    *error = where(file, n, full) + ": value " + n.as<std::string>() + " outside [" + std::to_string(lo) + ", " +
             std::to_string(hi) + "]";
    return false;
  }
  *out = v;
  return true;
}

bool readString(const std::string& file, const YAML::Node& parent, const std::string& key, std::string* out,
                std::string* error) {
  const YAML::Node n = parent[key];
  if (!n || !n.IsScalar() || n.as<std::string>().empty()) {
    *error = where(file, n ? n : parent, key) + ": missing or not a string";
    return false;
  }
  *out = n.as<std::string>();
  return true;
}

// A list of three finite numbers (m or rad), absent = zeros.
bool readVector3(const std::string& file, const YAML::Node& parent, const std::string& context, const std::string& key,
                 Eigen::Vector3d* out, std::string* error) {
  const YAML::Node n = parent[key];
  *out = Eigen::Vector3d::Zero();
  if (!n) return true;
  if (!n.IsSequence() || n.size() != 3) {
    *error = where(file, n, context + "." + key) + ": must list 3 numbers";
    return false;
  }
  for (size_t i = 0; i < 3; ++i) {
    double v = NAN;
    try {
      v = n[i].as<double>();
    } catch (const YAML::Exception&) {
    }
    if (!std::isfinite(v) || std::abs(v) > 10.0) {
      *error = where(file, n, context + "." + key) + ": not 3 finite numbers within ±10";
      return false;
    }
    (*out)[static_cast<int>(i)] = v;
  }
  return true;
}

// `sole_frame`: a link of the URDF by name, or {name, parent, xyz, rpy}: a frame fixed to a link of the URDF.
bool readSoleFrame(const std::string& file, const YAML::Node& leg, const std::string& context, LegConfig* out,
                   std::string* error) {
  const YAML::Node n = leg["sole_frame"];
  if (!n || !n.IsMap()) return readString(file, leg, "sole_frame", &out->sole_frame, error);
  const std::string here = context + ".sole_frame";
  Eigen::Vector3d xyz, rpy;
  if (!checkKeys(file, n, {"name", "parent", "xyz", "rpy"}, here, error) ||
      !readString(file, n, "name", &out->sole_frame, error) ||
      !readString(file, n, "parent", &out->sole_parent, error) || !readVector3(file, n, here, "xyz", &xyz, error) ||
      !readVector3(file, n, here, "rpy", &rpy, error))
    return false;
  out->sole_offset = Eigen::Isometry3d::Identity();
  out->sole_offset.translation() = xyz;
  out->sole_offset.linear() =
      (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
       Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
          .toRotationMatrix();
  return true;
}

// `action_set`: name: number, or name: [numbers] (finite; their meaning and ranges are the action set's).
bool readActionSet(const std::string& file, const YAML::Node& root, std::map<std::string, std::vector<double>>* out,
                   std::string* error) {
  const YAML::Node n = root["action_set"];
  if (!n) return true;
  if (!n.IsMap()) {
    *error = where(file, n, "action_set") + ": must be a map of name: value or name: [values]";
    return false;
  }
  for (const auto& kv : n) {
    const std::string key = kv.first.as<std::string>();
    std::vector<double> values;
    bool ok = kv.second.IsScalar() || (kv.second.IsSequence() && kv.second.size() > 0);
    try {
      if (kv.second.IsScalar()) values.push_back(kv.second.as<double>());
      if (kv.second.IsSequence())
        for (const auto& v : kv.second) values.push_back(v.as<double>());
    } catch (const YAML::Exception&) {
      ok = false;
    }
    for (double v : values) ok = ok && std::isfinite(v);
    if (!ok) {
      *error = where(file, kv.second, "action_set." + key) + ": not a finite number or list of numbers";
      return false;
    }
    (*out)[key] = values;
  }
  return true;
}

}  // namespace

const char* toString(ConfigStatus s) {
  switch (s) {
    case ConfigStatus::kOk:
      return "ok";
    case ConfigStatus::kFileNotFound:
      return "file not found";
    case ConfigStatus::kParseError:
      return "YAML parse error";
    case ConfigStatus::kInvalid:
      return "invalid config";
  }
  return "?";
}

std::string descriptionDirectory() {
  const char* env = std::getenv("REPLAN_DESCRIPTION_DIR");
  if (env && *env) return env;
  return REPLAN_DESCRIPTION_DIR;
}

std::string resolveRobotConfigPath(const std::string& name_or_path) {
  const bool is_path = name_or_path.find('/') != std::string::npos ||
                       (name_or_path.size() > 5 && name_or_path.substr(name_or_path.size() - 5) == ".yaml");
  if (is_path) return name_or_path;
  return descriptionDirectory() + "/config/" + name_or_path + ".yaml";
}

ConfigStatus loadRobotConfig(const std::string& path, RobotConfig* config, std::string* error) {
  std::string err;
  if (!error) error = &err;
  std::ifstream probe(path);
  if (!probe) {
    *error = "cannot open robot config '" + path + "'";
    return ConfigStatus::kFileNotFound;
  }
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    *error = path + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg;
    return ConfigStatus::kParseError;
  }
  RobotConfig c;
  c.source_path = path;
  if (!checkKeys(path, root,
                 {"name", "urdf", "base_link", "legs", "sole", "standing", "upper_body_posture", "gait", "action_set"},
                 "", error))
    return ConfigStatus::kInvalid;
  std::string urdf;
  if (!readString(path, root, "name", &c.name, error) || !readString(path, root, "urdf", &urdf, error) ||
      !readString(path, root, "base_link", &c.base_link, error))
    return ConfigStatus::kInvalid;
  c.urdf_path = urdf[0] == '/' ? urdf : dirname(path) + "/" + urdf;

  const YAML::Node legs = root["legs"];
  if (!legs || !checkKeys(path, legs, {"left", "right"}, "legs", error)) {
    if (!legs) *error = where(path, root, "legs") + ": missing";
    return ConfigStatus::kInvalid;
  }
  for (int s = 0; s < 2; ++s) {
    const std::string side = s == 0 ? "left" : "right";
    const YAML::Node leg = legs[side];
    if (!leg) {
      *error = where(path, legs, "legs." + side) + ": missing";
      return ConfigStatus::kInvalid;
    }
    if (!checkKeys(path, leg, {"sole_frame", "joints"}, "legs." + side, error) ||
        !readSoleFrame(path, leg, "legs." + side, &c.legs[s], error))
      return ConfigStatus::kInvalid;
    const YAML::Node joints = leg["joints"];
    if (!joints || !joints.IsSequence() || joints.size() != 6) {
      *error = where(path, joints ? joints : leg, "legs." + side + ".joints") + ": must list 6 joint names";
      return ConfigStatus::kInvalid;
    }
    for (const auto& j : joints) c.legs[s].joints.push_back(j.as<std::string>());
  }

  const YAML::Node sole = root["sole"];
  if (!sole || !checkKeys(path, sole, {"length", "width"}, "sole", error)) {
    if (!sole) *error = where(path, root, "sole") + ": missing";
    return ConfigStatus::kInvalid;
  }
  if (!readDouble(path, sole, "sole", "length", 0.01, 1.0, &c.sole_length, error) ||
      !readDouble(path, sole, "sole", "width", 0.01, 1.0, &c.sole_width, error))
    return ConfigStatus::kInvalid;

  const YAML::Node standing = root["standing"];
  if (!standing || !checkKeys(path, standing, {"feet_separation", "waist_height"}, "standing", error)) {
    if (!standing) *error = where(path, root, "standing") + ": missing";
    return ConfigStatus::kInvalid;
  }
  if (!readDouble(path, standing, "standing", "feet_separation", 0.01, 2.0, &c.feet_separation, error) ||
      !readDouble(path, standing, "standing", "waist_height", 0.05, 3.0, &c.standing_waist_height, error))
    return ConfigStatus::kInvalid;
  if (c.feet_separation < c.sole_width) {
    *error = where(path, standing, "standing.feet_separation") + ": smaller than the sole width, the feet overlap";
    return ConfigStatus::kInvalid;
  }

  for (const char* section : {"upper_body_posture", "gait"}) {
    const YAML::Node n = root[section];
    if (!n) continue;
    if (!n.IsMap()) {
      *error = where(path, n, section) + ": must be a map of name: value";
      return ConfigStatus::kInvalid;
    }
    auto& target = std::string(section) == "gait" ? c.gait : c.upper_body_posture;
    for (const auto& kv : n) {
      const std::string key = kv.first.as<std::string>();
      double v;
      if (!readDouble(path, n, section, key, -1e6, 1e6, &v, error)) return ConfigStatus::kInvalid;
      target[key] = v;
    }
  }
  if (!readActionSet(path, root, &c.action_set, error)) return ConfigStatus::kInvalid;
  *config = std::move(c);
  return ConfigStatus::kOk;
}

Eigen::VectorXd Robot::composeConfiguration(const Vector6d& q_left, const Vector6d& q_right) const {
  Eigen::VectorXd q = model.neutralConfiguration();
  for (const auto& kv : config.upper_body_posture) q[model.joints()[model.jointIndex(kv.first)].q_index] = kv.second;
  for (int i = 0; i < 6; ++i) {
    q[legs[0].qIndices()[i]] = q_left[i];
    q[legs[1].qIndices()[i]] = q_right[i];
  }
  return q;
}

std::vector<std::string> Robot::legJointNames() const {
  std::vector<std::string> names = legs[0].jointNames();
  names.insert(names.end(), legs[1].jointNames().begin(), legs[1].jointNames().end());
  return names;
}

ConfigStatus loadRobot(const std::string& name_or_path, Robot* robot, std::string* error) {
  std::string err;
  if (!error) error = &err;
  Robot r;
  const std::string path = resolveRobotConfigPath(name_or_path);
  ConfigStatus status = loadRobotConfig(path, &r.config, error);
  if (status != ConfigStatus::kOk) return status;
  if (RobotModel::fromUrdfFile(r.config.urdf_path, &r.model, error) != ModelStatus::kOk) return ConfigStatus::kInvalid;
  if (r.model.linkIndex(r.config.base_link) < 0) {
    *error = path + ": base_link '" + r.config.base_link + "' is not a link of " + r.config.urdf_path;
    return ConfigStatus::kInvalid;
  }
  for (int s = 0; s < 2; ++s) {
    const LegConfig& leg = r.config.legs[s];
    std::string why;
    if (!leg.sole_parent.empty() && !r.model.addFixedFrame(leg.sole_frame, leg.sole_parent, leg.sole_offset, &why)) {
      *error = path + ": legs." + (s == 0 ? "left" : "right") + ".sole_frame: " + why + " of " + r.config.urdf_path;
      return ConfigStatus::kInvalid;
    }
  }
  for (int s = 0; s < 2; ++s) {
    std::string why;
    if (!r.legs[s].build(r.model, r.config.base_link, r.config.legs[s].sole_frame, r.config.legs[s].joints, &why)) {
      *error = path + ": legs." + (s == 0 ? "left" : "right") + ": " + why;
      return ConfigStatus::kInvalid;
    }
  }
  std::set<std::string> leg_joints;
  for (const auto& leg : r.config.legs) leg_joints.insert(leg.joints.begin(), leg.joints.end());
  for (const auto& kv : r.config.upper_body_posture) {
    const int j = r.model.jointIndex(kv.first);
    if (j < 0 || !r.model.joints()[j].actuated()) {
      *error = path + ": upper_body_posture: '" + kv.first + "' is not an actuated joint of " + r.config.urdf_path;
      return ConfigStatus::kInvalid;
    }
    if (leg_joints.count(kv.first)) {
      *error = path + ": upper_body_posture: '" + kv.first + "' is a leg joint";
      return ConfigStatus::kInvalid;
    }
    const Joint& jt = r.model.joints()[j];
    if (kv.second < jt.lower || kv.second > jt.upper) {
      *error = path + ": upper_body_posture: '" + kv.first + "' = " + std::to_string(kv.second) +
               " is outside its URDF limits";
      return ConfigStatus::kInvalid;
    }
  }
  *robot = std::move(r);
  return ConfigStatus::kOk;
}

std::shared_ptr<const Robot> loadRobotShared(const std::string& name_or_path, std::string* error) {
  auto robot = std::make_shared<Robot>();
  if (loadRobot(name_or_path, robot.get(), error) != ConfigStatus::kOk) return nullptr;
  return robot;
}

}  // namespace replan
