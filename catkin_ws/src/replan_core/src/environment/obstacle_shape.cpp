#include "replan_core/environment/obstacle_shape.h"

#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <assimp/Importer.hpp>
#include <cmath>
#include <sstream>

namespace replan {

const char* toString(MapStatus s) {
  switch (s) {
    case MapStatus::kOk:
      return "ok";
    case MapStatus::kNonFinitePose:
      return "non-finite pose";
    case MapStatus::kNonUnitQuaternion:
      return "non-unit quaternion";
    case MapStatus::kDegenerateShape:
      return "degenerate shape";
    case MapStatus::kShapeTooLarge:
      return "shape too large";
    case MapStatus::kUnknownObstacle:
      return "unknown obstacle";
    case MapStatus::kEmptyId:
      return "empty obstacle id";
    case MapStatus::kNonFinitePoint:
      return "non-finite sensor origin";
    case MapStatus::kFileNotFound:
      return "file not found";
    case MapStatus::kParseError:
      return "parse error";
    case MapStatus::kDuplicateId:
      return "duplicate obstacle id";
    case MapStatus::kBadParameters:
      return "bad parameters";
  }
  return "?";
}

const char* toString(ObstacleShape::Type t) {
  switch (t) {
    case ObstacleShape::Type::kBox:
      return "box";
    case ObstacleShape::Type::kCylinder:
      return "cylinder";
    case ObstacleShape::Type::kSphere:
      return "sphere";
    case ObstacleShape::Type::kMesh:
      return "mesh";
  }
  return "?";
}

ObstacleShape ObstacleShape::box(double x, double y, double z) {
  ObstacleShape s;
  s.type = Type::kBox;
  s.size = {x, y, z};
  return s;
}
ObstacleShape ObstacleShape::cylinder(double radius, double height) {
  ObstacleShape s;
  s.type = Type::kCylinder;
  s.size = {radius, height, 0.0};
  return s;
}
ObstacleShape ObstacleShape::sphere(double radius) {
  ObstacleShape s;
  s.type = Type::kSphere;
  s.size = {radius, 0.0, 0.0};
  return s;
}

Eigen::Vector3d ObstacleShape::localHalfExtents() const {
  switch (type) {
    case Type::kBox:
      return 0.5 * size;
    case Type::kCylinder:
      return {size.x(), size.x(), 0.5 * size.y()};
    case Type::kSphere:
      return Eigen::Vector3d::Constant(size.x());
    case Type::kMesh: {
      Eigen::Vector3d m = Eigen::Vector3d::Zero();
      for (const auto& v : vertices) m = m.cwiseMax(v.cwiseAbs());
      return m;
    }
  }
  return Eigen::Vector3d::Zero();
}

ObstaclePose ObstaclePose::fromXyzRpy(double x, double y, double z, double roll, double pitch, double yaw) {
  ObstaclePose p;
  p.position = {x, y, z};
  p.orientation = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                  Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                  Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX());
  return p;
}

Eigen::Isometry3d ObstaclePose::isometry() const {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = position;
  t.linear() = orientation.normalized().toRotationMatrix();
  return t;
}

MapStatus validatePose(const ObstaclePose& pose, std::string* error) {
  const Eigen::Vector4d q = pose.orientation.coeffs();
  if (!pose.position.allFinite() || !q.allFinite()) {
    if (error) *error = "pose has NaN or inf values";
    return MapStatus::kNonFinitePose;
  }
  const double n = q.norm();
  if (std::abs(n - 1.0) > kQuaternionNormTolerance) {
    if (error) {
      std::ostringstream os;
      os << "quaternion norm " << n << " is not 1 (tolerance " << kQuaternionNormTolerance << ")";
      *error = os.str();
    }
    return MapStatus::kNonUnitQuaternion;
  }
  return MapStatus::kOk;
}

MapStatus validateShape(const ObstacleShape& shape, std::string* error) {
  auto fail = [&](const std::string& why) {
    if (error) *error = std::string(toString(shape.type)) + ": " + why;
    return MapStatus::kDegenerateShape;
  };
  switch (shape.type) {
    case ObstacleShape::Type::kBox:
      if (!shape.size.allFinite() || shape.size.minCoeff() <= 0.0) return fail("every size must be finite and > 0");
      break;
    case ObstacleShape::Type::kCylinder:
      if (!std::isfinite(shape.size.x()) || !std::isfinite(shape.size.y()) || shape.size.x() <= 0.0 ||
          shape.size.y() <= 0.0)
        return fail("radius and height must be finite and > 0");
      break;
    case ObstacleShape::Type::kSphere:
      if (!std::isfinite(shape.size.x()) || shape.size.x() <= 0.0) return fail("radius must be finite and > 0");
      break;
    case ObstacleShape::Type::kMesh: {
      if (shape.vertices.size() < 4 || shape.triangles.size() < 4) return fail("a closed mesh needs >= 4 triangles");
      for (const auto& v : shape.vertices)
        if (!v.allFinite()) return fail("vertex with NaN or inf");
      const int nv = static_cast<int>(shape.vertices.size());
      double volume6 = 0.0;  // signed volume x 6 (divergence theorem); zero for a flat or open-looking mesh
      for (const auto& t : shape.triangles) {
        if (t.minCoeff() < 0 || t.maxCoeff() >= nv) return fail("triangle index out of range");
        volume6 += shape.vertices[t[0]].dot(shape.vertices[t[1]].cross(shape.vertices[t[2]]));
      }
      if (std::abs(volume6) < 1e-12) return fail("mesh encloses no volume");
      break;
    }
  }
  return MapStatus::kOk;
}

MapStatus loadMeshShape(const std::string& path, double scale, ObstacleShape* shape, std::string* error) {
  if (!std::isfinite(scale) || scale <= 0.0) {
    if (error) *error = "mesh scale must be finite and > 0";
    return MapStatus::kDegenerateShape;
  }
  Assimp::Importer importer;
  const aiScene* scene =
      importer.ReadFile(path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_PreTransformVertices);
  if (!scene) {
    if (error) *error = path + ": " + importer.GetErrorString();
    return MapStatus::kParseError;
  }
  ObstacleShape s;
  s.type = ObstacleShape::Type::kMesh;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* mesh = scene->mMeshes[m];
    const int base = static_cast<int>(s.vertices.size());
    for (unsigned i = 0; i < mesh->mNumVertices; ++i)
      s.vertices.emplace_back(scale * mesh->mVertices[i].x, scale * mesh->mVertices[i].y, scale * mesh->mVertices[i].z);
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      if (mesh->mFaces[f].mNumIndices != 3) continue;
      const unsigned* idx = mesh->mFaces[f].mIndices;
      s.triangles.emplace_back(base + static_cast<int>(idx[0]), base + static_cast<int>(idx[1]),
                               base + static_cast<int>(idx[2]));
    }
  }
  const MapStatus st = validateShape(s, error);
  if (st != MapStatus::kOk) {
    if (error) *error = path + ": " + *error;
    return st;
  }
  *shape = std::move(s);
  return MapStatus::kOk;
}

}  // namespace replan
