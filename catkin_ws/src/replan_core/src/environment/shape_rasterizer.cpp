#include "replan_core/environment/shape_rasterizer.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace replan {

bool GridSpec::toKey(double x, int* key) const {
  const double k = std::floor(x / resolution) + key_offset;
  if (!(k >= 0.0 && k < 65536.0)) return false;
  *key = static_cast<int>(k);
  return true;
}

namespace {

// Closest point on triangle abc to p (Ericson, Real-Time Collision Detection, 5.1.5).
Eigen::Vector3d closestPointOnTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                       const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) return a;
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return a + ab * (d1 / (d1 - d3));
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return a + ac * (d2 / (d2 - d6));
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0) return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
  const double denom = 1.0 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

struct KeyBox {
  int lo[3], hi[3];
  size_t count() const {
    size_t n = 1;
    for (int i = 0; i < 3; ++i) n *= static_cast<size_t>(hi[i] - lo[i] + 1);
    return n;
  }
};

MapStatus keyBoxOf(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, const GridSpec& grid, KeyBox* box,
                   std::string* error) {
  for (int i = 0; i < 3; ++i) {
    if (!grid.toKey(lo[i], &box->lo[i]) || !grid.toKey(hi[i], &box->hi[i])) {
      if (error) *error = "shape extends beyond the map's key range";
      return MapStatus::kShapeTooLarge;
    }
  }
  return MapStatus::kOk;
}

MapStatus tooMany(size_t n, size_t max_cells, std::string* error) {
  if (error) {
    std::ostringstream os;
    os << "shape would occupy about " << n << " cells, more than the limit of " << max_cells;
    *error = os.str();
  }
  return MapStatus::kShapeTooLarge;
}

void rasterizeMesh(const ObstacleShape& shape, const Eigen::Isometry3d& pose, const GridSpec& grid, const KeyBox& kb,
                   std::vector<uint64_t>* cells) {
  const double h = 0.5 * grid.resolution;
  const double surface_reach = h * std::sqrt(3.0);  // a cell within this of the surface may touch it
  const int nx = kb.hi[0] - kb.lo[0] + 1, ny = kb.hi[1] - kb.lo[1] + 1, nz = kb.hi[2] - kb.lo[2] + 1;
  std::vector<char> mark(static_cast<size_t>(nx) * ny * nz, 0);
  auto at = [&](int i, int j, int k) -> char& { return mark[(static_cast<size_t>(i) * ny + j) * nz + k]; };
  std::vector<Eigen::Vector3d> v(shape.vertices.size());
  for (size_t i = 0; i < v.size(); ++i) v[i] = pose * shape.vertices[i];

  // Surface cells.
  for (const auto& t : shape.triangles) {
    const Eigen::Vector3d &a = v[t[0]], &b = v[t[1]], &c = v[t[2]];
    const Eigen::Vector3d lo = a.cwiseMin(b).cwiseMin(c).array() - surface_reach;
    const Eigen::Vector3d hi = a.cwiseMax(b).cwiseMax(c).array() + surface_reach;
    int l[3], u[3];
    for (int d = 0; d < 3; ++d) {
      grid.toKey(lo[d], &l[d]);
      grid.toKey(hi[d], &u[d]);
      l[d] = std::max(l[d], kb.lo[d]);
      u[d] = std::min(u[d], kb.hi[d]);
    }
    for (int i = l[0]; i <= u[0]; ++i)
      for (int j = l[1]; j <= u[1]; ++j)
        for (int k = l[2]; k <= u[2]; ++k) {
          const Eigen::Vector3d p(grid.cellCentre(i), grid.cellCentre(j), grid.cellCentre(k));
          if ((closestPointOnTriangle(p, a, b, c) - p).norm() <= surface_reach)
            at(i - kb.lo[0], j - kb.lo[1], k - kb.lo[2]) = 1;
        }
  }
  // Interior cells: parity of crossings along each vertical column through cell centres.
  std::vector<double> zs;
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j) {
      const double px = grid.cellCentre(kb.lo[0] + i), py = grid.cellCentre(kb.lo[1] + j);
      zs.clear();
      for (const auto& t : shape.triangles) {
        const Eigen::Vector3d &a = v[t[0]], &b = v[t[1]], &c = v[t[2]];
        const double d = (b.x() - a.x()) * (c.y() - a.y()) - (c.x() - a.x()) * (b.y() - a.y());
        if (std::abs(d) < 1e-15) continue;  // vertical triangle: the surface pass covers it
        const double l1 = ((b.x() - px) * (c.y() - py) - (c.x() - px) * (b.y() - py)) / d;
        const double l2 = ((c.x() - px) * (a.y() - py) - (a.x() - px) * (c.y() - py)) / d;
        const double l3 = 1.0 - l1 - l2;
        if (l1 < 0.0 || l2 < 0.0 || l3 < 0.0) continue;
        zs.push_back(l1 * a.z() + l2 * b.z() + l3 * c.z());
      }
      std::sort(zs.begin(), zs.end());
      for (size_t s = 0; s + 1 < zs.size(); s += 2)
        for (int k = 0; k < nz; ++k) {
          const double pz = grid.cellCentre(kb.lo[2] + k);
          if (pz >= zs[s] && pz <= zs[s + 1]) at(i, j, k) = 1;
        }
    }
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j)
      for (int k = 0; k < nz; ++k)
        if (at(i, j, k)) cells->push_back(packKey(octomap::OcTreeKey(kb.lo[0] + i, kb.lo[1] + j, kb.lo[2] + k)));
}

}  // namespace

MapStatus rasterizeShape(const ObstacleShape& shape, const Eigen::Isometry3d& pose, const GridSpec& grid,
                         size_t max_cells, std::vector<uint64_t>* cells, std::string* error) {
  cells->clear();
  const Eigen::Matrix3d r = pose.linear();
  const Eigen::Vector3d t = pose.translation();
  Eigen::Vector3d lo, hi;
  if (shape.type == ObstacleShape::Type::kMesh) {
    lo = Eigen::Vector3d::Constant(1e300);
    hi = -lo;
    for (const auto& v : shape.vertices) {
      const Eigen::Vector3d w = pose * v;
      lo = lo.cwiseMin(w);
      hi = hi.cwiseMax(w);
    }
  } else {
    const Eigen::Vector3d half = r.cwiseAbs() * shape.localHalfExtents();
    lo = t - half;
    hi = t + half;
  }
  KeyBox kb;
  const MapStatus st = keyBoxOf(lo, hi, grid, &kb, error);
  if (st != MapStatus::kOk) return st;
  // The bounding box of a rotated shape holds at most a few times its cells: bound the work before it starts.
  if (kb.count() > 4 * max_cells) return tooMany(kb.count(), max_cells, error);

  const double h = 0.5 * grid.resolution;
  if (shape.type == ObstacleShape::Type::kMesh) {
    rasterizeMesh(shape, pose, grid, kb, cells);
  } else {
    const Eigen::Vector3d half = shape.localHalfExtents();
    // Projected half-width of a cell on each shape axis: the separating-axis bound for those axes.
    const Eigen::Vector3d cell_reach = h * r.cwiseAbs().colwise().sum().transpose();
    const Eigen::Vector3d axis = r.col(2);
    const bool upright = std::abs(axis.z()) > 1.0 - 1e-9;
    const double radius = shape.size.x();
    const double res = grid.resolution;
    // Each test is monotone along a column of cells (fixed i, j): solve it for the range of k instead of
    // testing every cell, which keeps a moving obstacle's update well under a millisecond.
    for (int i = kb.lo[0]; i <= kb.hi[0]; ++i)
      for (int j = kb.lo[1]; j <= kb.hi[1]; ++j) {
        const Eigen::Vector3d c0(grid.cellCentre(i), grid.cellCentre(j), grid.cellCentre(kb.lo[2]));
        const Eigen::Vector3d d0 = c0 - t;
        double k_lo = 0.0, k_hi = static_cast<double>(kb.hi[2] - kb.lo[2]);
        // |a + k b| < lim: cells that only touch the shape's faces stay free (a box standing on the floor does not
        // occupy the layer below it).
        auto clip = [&](double a, double b, double lim) {
          lim -= 1e-9;
          if (std::abs(b) < 1e-12) {
            if (std::abs(a) > lim) k_hi = -1.0;
            return;
          }
          double lo = (-lim - a) / b, hi = (lim - a) / b;
          if (lo > hi) std::swap(lo, hi);
          k_lo = std::max(k_lo, lo);
          k_hi = std::min(k_hi, hi);
        };
        switch (shape.type) {
          case ObstacleShape::Type::kBox: {
            const Eigen::Vector3d a = r.transpose() * d0, b = res * r.row(2).transpose();
            for (int m = 0; m < 3; ++m) clip(a[m], b[m], half[m] + cell_reach[m]);
            break;
          }
          case ObstacleShape::Type::kCylinder: {
            if (upright) {
              const double dx = std::max(std::abs(d0.x()) - h, 0.0), dy = std::max(std::abs(d0.y()) - h, 0.0);
              if (dx * dx + dy * dy > radius * radius) {
                k_hi = -1.0;
                break;
              }
              clip(d0.z(), res, half.z() + h);
            } else {
              // A tilted cylinder: test each cell of the column.
              for (int k = kb.lo[2]; k <= kb.hi[2]; ++k) {
                const Eigen::Vector3d d = d0 + Eigen::Vector3d(0, 0, (k - kb.lo[2]) * res);
                const double axial = d.dot(axis);
                if (std::abs(axial) <= half.z() + cell_reach.z() &&
                    (d - axial * axis).norm() <= radius + h * std::sqrt(3.0))
                  cells->push_back(packKey(octomap::OcTreeKey(i, j, k)));
              }
              k_hi = -1.0;
            }
            break;
          }
          case ObstacleShape::Type::kSphere: {
            const double ex = std::max(std::abs(d0.x()) - h, 0.0), ey = std::max(std::abs(d0.y()) - h, 0.0);
            const double rem = radius * radius - ex * ex - ey * ey;
            if (rem < 0.0) {
              k_hi = -1.0;
              break;
            }
            clip(d0.z(), res, std::sqrt(rem) + h);
            break;
          }
          case ObstacleShape::Type::kMesh:
            k_hi = -1.0;
            break;
        }
        const int k0 = static_cast<int>(std::ceil(k_lo)), k1 = static_cast<int>(std::floor(k_hi));
        for (int k = k0; k <= k1; ++k) cells->push_back(packKey(octomap::OcTreeKey(i, j, kb.lo[2] + k)));
      }
  }
  if (cells->size() > max_cells) {
    const size_t n = cells->size();
    cells->clear();
    return tooMany(n, max_cells, error);
  }
  return MapStatus::kOk;
}

}  // namespace replan
