#include "replan_core/model/convex_hull.h"

extern "C" {
#include <libqhull_r/qhull_ra.h>
}

#include <Eigen/Eigenvalues>
#include <cstdio>
#include <limits>
#include <unordered_map>

namespace replan {
namespace {

// The box with rotation `axes` (columns) around `points`; replaces the best one when smaller.
void tryAxes(const std::vector<Eigen::Vector3d>& points, const Eigen::Matrix3d& axes, double* best_volume,
             Eigen::Isometry3d* frame, Eigen::Vector3d* half) {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (const auto& p : points) {
    const Eigen::Vector3d l = axes.transpose() * p;
    lo = lo.cwiseMin(l);
    hi = hi.cwiseMax(l);
  }
  const Eigen::Vector3d h = 0.5 * (hi - lo);
  const double volume = h.prod();
  if (volume >= *best_volume) return;
  *best_volume = volume;
  *half = h;
  frame->linear() = axes;
  frame->translation() = axes * (0.5 * (hi + lo));
}

// Principal axes of `points` projected on the plane through the origin with unit normal `n` (n first if given).
Eigen::Matrix3d principalAxes(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d* n) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : points) mean += p;
  mean /= static_cast<double>(points.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  const Eigen::Matrix3d project = n ? Eigen::Matrix3d(Eigen::Matrix3d::Identity() - *n * n->transpose())
                                    : Eigen::Matrix3d(Eigen::Matrix3d::Identity());
  for (const auto& p : points) {
    const Eigen::Vector3d d = project * (p - mean);
    cov += d * d.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  Eigen::Matrix3d axes = eig.eigenvectors();
  if (n) {
    // The two largest eigenvectors lie in the plane; the smallest is ±n.
    axes.col(0) = *n;
    axes.col(2) = axes.col(0).cross(axes.col(1)).normalized();
    axes.col(1) = axes.col(2).cross(axes.col(0));
  } else if (axes.determinant() < 0.0) {
    axes.col(2) = -axes.col(2);
  }
  return axes;
}

}  // namespace

void tightBox(const std::vector<Eigen::Vector3d>& points, const ConvexHull& hull, Eigen::Isometry3d* frame,
              Eigen::Vector3d* half) {
  const std::vector<Eigen::Vector3d>& pts = hull.vertices.empty() ? points : hull.vertices;
  double best = std::numeric_limits<double>::infinity();
  *frame = Eigen::Isometry3d::Identity();
  tryAxes(pts, Eigen::Matrix3d::Identity(), &best, frame, half);
  tryAxes(pts, principalAxes(pts, nullptr), &best, frame, half);
  for (const auto& t : hull.triangles) {
    const Eigen::Vector3d& a = hull.vertices[static_cast<size_t>(t[0])];
    const Eigen::Vector3d n =
        (hull.vertices[static_cast<size_t>(t[1])] - a).cross(hull.vertices[static_cast<size_t>(t[2])] - a);
    if (n.norm() < 1e-12) continue;
    const Eigen::Vector3d u = n.normalized();
    tryAxes(pts, principalAxes(pts, &u), &best, frame, half);
  }
}

bool convexHull(const std::vector<Eigen::Vector3d>& points, ConvexHull* hull, std::string* error) {
  hull->vertices.clear();
  hull->triangles.clear();
  if (points.size() < 4) {
    if (error) *error = "convex hull: fewer than 4 points";
    return false;
  }
  std::vector<coordT> coords;
  coords.reserve(3 * points.size());
  for (const auto& p : points) coords.insert(coords.end(), {p.x(), p.y(), p.z()});
  qhT qh_storage;
  qhT* qh = &qh_storage;
  qh_zero(qh, stderr);
  // Qt: triangulated output; no output file, errors to /dev/null-like silence (the exit code says it).
  char flags[] = "qhull Qt";
  FILE* sink = std::fopen("/dev/null", "w");
  const int exit_code =
      qh_new_qhull(qh, 3, static_cast<int>(points.size()), coords.data(), False, flags, nullptr, sink ? sink : stderr);
  bool ok = exit_code == 0;
  if (ok) {
    std::unordered_map<int, int> index;  // input point id -> hull vertex index
    facetT* facet;
    FORALLfacets {
      if (facet->upperdelaunay || qh_setsize(qh, facet->vertices) != 3) continue;
      std::array<int, 3> tri;
      int k = 0;
      vertexT* vertex;
      vertexT** vertexp;
      FOREACHvertex_(facet->vertices) {
        const int id = qh_pointid(qh, vertex->point);
        auto it = index.find(id);
        if (it == index.end()) {
          it = index.emplace(id, static_cast<int>(hull->vertices.size())).first;
          hull->vertices.push_back(points[static_cast<size_t>(id)]);
        }
        tri[static_cast<size_t>(k++)] = it->second;
      }
      // Orient by the facet's outward normal rather than by qhull's vertex order.
      const Eigen::Vector3d& a = hull->vertices[static_cast<size_t>(tri[0])];
      const Eigen::Vector3d n =
          (hull->vertices[static_cast<size_t>(tri[1])] - a).cross(hull->vertices[static_cast<size_t>(tri[2])] - a);
      if (n.dot(Eigen::Vector3d(facet->normal[0], facet->normal[1], facet->normal[2])) < 0.0) std::swap(tri[1], tri[2]);
      hull->triangles.push_back(tri);
    }
    ok = hull->triangles.size() >= 4;
  }
  if (!ok && error) *error = "convex hull: qhull failed (exit " + std::to_string(exit_code) + "): points coplanar?";
  qh_freeqhull(qh, !qh_ALL);
  int curlong, totlong;
  qh_memfreeshort(qh, &curlong, &totlong);
  if (sink) std::fclose(sink);
  return ok;
}

}  // namespace replan
