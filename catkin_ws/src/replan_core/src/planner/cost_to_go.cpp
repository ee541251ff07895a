#include "replan_core/planner/cost_to_go.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>

#include "replan_core/environment/floor_zones.h"
#include "replan_core/environment/occupancy_map.h"

namespace replan {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

struct Move {
  int dx, dy;
  double length;  ///< in cells
};
// 16-connected: the knight moves bring the field's paths within a few percent of Euclidean lengths.
const Move kMoves[] = {{1, 0, 1.0},        {-1, 0, 1.0},       {0, 1, 1.0},         {0, -1, 1.0},
                       {1, 1, M_SQRT2},    {1, -1, M_SQRT2},   {-1, 1, M_SQRT2},    {-1, -1, M_SQRT2},
                       {1, 2, 2.2360680},  {2, 1, 2.2360680},  {-1, 2, 2.2360680},  {-2, 1, 2.2360680},
                       {1, -2, 2.2360680}, {2, -1, 2.2360680}, {-1, -2, 2.2360680}, {-2, -1, 2.2360680}};

using Entry = std::pair<double, int>;
using MinQueue = std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>>;

/// Metres from each cell centre to the nearest seed cell's centre (8-connected chamfer), kInf without seeds.
std::vector<double> distanceTransform(const FieldRaster& r, const std::vector<char>& seed) {
  std::vector<double> d(seed.size(), kInf);
  MinQueue open;
  for (size_t i = 0; i < seed.size(); ++i) {
    if (seed[i]) {
      d[i] = 0.0;
      open.emplace(0.0, static_cast<int>(i));
    }
  }
  while (!open.empty()) {
    const auto [di, i] = open.top();
    open.pop();
    if (di > d[static_cast<size_t>(i)]) continue;
    const int ix = i % r.nx, iy = i / r.nx;
    for (int k = 0; k < 8; ++k) {
      const int jx = ix + kMoves[k].dx, jy = iy + kMoves[k].dy;
      if (!r.inside(jx, jy)) continue;
      const int j = r.index(jx, jy);
      const double dj = di + kMoves[k].length * r.cell;
      if (dj < d[static_cast<size_t>(j)]) {
        d[static_cast<size_t>(j)] = dj;
        open.emplace(dj, j);
      }
    }
  }
  return d;
}
}  // namespace

void FieldRaster::resize(const Eigen::AlignedBox2d& box, double cell_size) {
  cell = cell_size;
  origin = box.min();
  nx = std::max(1, static_cast<int>(std::ceil(box.sizes().x() / cell)));
  ny = std::max(1, static_cast<int>(std::ceil(box.sizes().y() / cell)));
  top.assign(static_cast<size_t>(nx) * ny, 0.0f);
  zone.assign(static_cast<size_t>(nx) * ny, 0);
}

void FieldRaster::cellOf(const Eigen::Vector2d& p, int* ix, int* iy) const {
  *ix = std::clamp(static_cast<int>(std::floor((p.x() - origin.x()) / cell)), 0, nx - 1);
  *iy = std::clamp(static_cast<int>(std::floor((p.y() - origin.y()) / cell)), 0, ny - 1);
}

void rasterizeWorld(const OccupancyMap& map, const FloorZones* zones, double body_top, FieldRaster* raster) {
  std::fill(raster->top.begin(), raster->top.end(), 0.0f);
  std::fill(raster->zone.begin(), raster->zone.end(), 0);
  const octomap::OcTree& tree = map.octree();
  const Eigen::Vector2d hi = raster->origin + raster->cell * Eigen::Vector2d(raster->nx, raster->ny);
  const octomap::point3d bmin(raster->origin.x(), raster->origin.y(), 0.0), bmax(hi.x(), hi.y(), body_top);
  for (auto it = tree.begin_leafs_bbx(bmin, bmax); it != tree.end_leafs_bbx(); ++it) {
    if (!tree.isNodeOccupied(*it)) continue;
    const double half = 0.5 * it.getSize();
    const octomap::point3d c = it.getCoordinate();
    const float top = static_cast<float>(std::min<double>(c.z() + half, body_top));
    if (top <= 0.0f) continue;
    int x0, y0, x1, y1;
    raster->cellOf(Eigen::Vector2d(c.x() - half, c.y() - half), &x0, &y0);
    raster->cellOf(Eigen::Vector2d(c.x() + half - 1e-9, c.y() + half - 1e-9), &x1, &y1);
    for (int iy = y0; iy <= y1; ++iy) {
      for (int ix = x0; ix <= x1; ++ix) {
        float& t = raster->top[static_cast<size_t>(raster->index(ix, iy))];
        t = std::max(t, top);
      }
    }
  }
  if (!zones || zones->zones().empty()) return;
  for (int iy = 0; iy < raster->ny; ++iy) {
    for (int ix = 0; ix < raster->nx; ++ix) {
      const Eigen::Vector2d c = raster->centre(ix, iy);
      raster->zone[static_cast<size_t>(raster->index(ix, iy))] =
          zones->soleTouches(Pose2D(c.x(), c.y(), 0.0), raster->cell, raster->cell) ? 1 : 0;
    }
  }
}

void CostToGo::build(const FieldRaster& raster, const Eigen::Vector2d& goal) {
  raster_ = raster;
  goal_ = goal;
  computeCellCosts();
  propagate(goal);
}

void CostToGo::computeCellCosts() {
  const size_t n = raster_.top.size();
  std::vector<char> tall(n, 0), zone(n, 0);
  for (size_t i = 0; i < n; ++i) {
    tall[i] = raster_.top[i] > options_.step_over_height;
    zone[i] = raster_.zone[i] != 0;
  }
  const std::vector<double> d_tall = distanceTransform(raster_, tall);
  const std::vector<double> d_zone = distanceTransform(raster_, zone);
  const double blocked = options_.hard ? kInf : options_.blocked_cost;
  const double ramp = std::max(1e-6, options_.body_clearance - options_.min_clearance);
  step_cost_.assign(n, 1.0f);
  for (size_t i = 0; i < n; ++i) {
    // From a cell centre to the obstacle's surface: half a cell nearer than to its centre.
    const double dt = d_tall[i] - 0.5 * raster_.cell, dz = d_zone[i] - 0.5 * raster_.cell;
    double c = 1.0;
    if (dt < options_.min_clearance || dz < options_.zone_clearance) {
      c = blocked;
    } else if (dt < options_.body_clearance) {
      c = 1.0 + 2.0 * (options_.body_clearance - dt) / ramp;
    }
    if (raster_.top[i] > 0.0f && !tall[i]) c = std::max(c, options_.bar_cost);
    step_cost_[i] = static_cast<float>(c);
  }
}

void CostToGo::propagate(const Eigen::Vector2d& goal) {
  const size_t n = step_cost_.size();
  cost_.assign(n, kInf);
  parent_.assign(n, -1);
  int gx, gy;
  raster_.cellOf(goal, &gx, &gy);
  const int g = raster_.index(gx, gy);
  cost_[static_cast<size_t>(g)] = 0.0;
  MinQueue open;
  open.emplace(0.0, g);
  while (!open.empty()) {
    const auto [ci, i] = open.top();
    open.pop();
    if (ci > cost_[static_cast<size_t>(i)]) continue;
    const int ix = i % raster_.nx, iy = i / raster_.nx;
    for (const Move& m : kMoves) {
      const int jx = ix + m.dx, jy = iy + m.dy;
      if (!raster_.inside(jx, jy)) continue;
      const int j = raster_.index(jx, jy);
      // The mean cost of the cells the move touches (half of each end: exact across a straight band): both ends,
      // and for a knight move the two cells it passes between.
      double c = 0.5 * (step_cost_[static_cast<size_t>(i)] + step_cost_[static_cast<size_t>(j)]);
      if (std::abs(m.dx) + std::abs(m.dy) == 3) {
        const int sx = m.dx / 2, sy = m.dy / 2;
        c = 0.5 * c + 0.25 * (step_cost_[static_cast<size_t>(raster_.index(ix + sx, iy + sy))] +
                              step_cost_[static_cast<size_t>(raster_.index(ix + m.dx - sx, iy + m.dy - sy))]);
      }
      if (!std::isfinite(c)) continue;
      const double cj = ci + c * m.length * raster_.cell;
      if (cj < cost_[static_cast<size_t>(j)]) {
        cost_[static_cast<size_t>(j)] = cj;
        parent_[static_cast<size_t>(j)] = i;
        open.emplace(cj, j);
      }
    }
  }
}

double CostToGo::cellCost(const Eigen::Vector2d& p) const {
  if (step_cost_.empty()) return 1.0;
  int ix, iy;
  raster_.cellOf(p, &ix, &iy);
  return step_cost_[static_cast<size_t>(raster_.index(ix, iy))];
}

double CostToGo::value(const Eigen::Vector2d& p) const {
  if (cost_.empty()) return (p - goal_).norm();
  // Bilinear between the four nearest cell centres; an unreached one falls back to the nearest cell.
  const Eigen::Vector2d u = (p - raster_.origin) / raster_.cell - Eigen::Vector2d(0.5, 0.5);
  const int x0 = std::clamp(static_cast<int>(std::floor(u.x())), 0, raster_.nx - 1);
  const int y0 = std::clamp(static_cast<int>(std::floor(u.y())), 0, raster_.ny - 1);
  const int x1 = std::min(x0 + 1, raster_.nx - 1), y1 = std::min(y0 + 1, raster_.ny - 1);
  const double fx = std::clamp(u.x() - x0, 0.0, 1.0), fy = std::clamp(u.y() - y0, 0.0, 1.0);
  const double v00 = cellValue(x0, y0), v10 = cellValue(x1, y0), v01 = cellValue(x0, y1), v11 = cellValue(x1, y1);
  // Beyond the grid: the way to its edge, at 1 per m.
  const Eigen::Vector2d lo = raster_.origin,
                        hi = raster_.origin + raster_.cell * Eigen::Vector2d(raster_.nx, raster_.ny);
  const double outside = (p - p.cwiseMax(lo).cwiseMin(hi)).norm();
  if (std::isfinite(v00) && std::isfinite(v10) && std::isfinite(v01) && std::isfinite(v11)) {
    return outside + (1 - fy) * ((1 - fx) * v00 + fx * v10) + fy * ((1 - fx) * v01 + fx * v11);
  }
  int ix, iy;
  raster_.cellOf(p, &ix, &iy);
  return outside + cellValue(ix, iy);
}

Eigen::Vector2d CostToGo::descentPoint(const Eigen::Vector2d& p, double lookahead) const {
  if (parent_.empty()) return goal_;
  int ix, iy;
  raster_.cellOf(p, &ix, &iy);
  int i = raster_.index(ix, iy);
  Eigen::Vector2d at = p;
  double walked = 0.0;
  while (parent_[static_cast<size_t>(i)] >= 0) {
    const int j = parent_[static_cast<size_t>(i)];
    const Eigen::Vector2d next = raster_.centre(j % raster_.nx, j / raster_.nx);
    walked += (next - at).norm();
    at = next;
    i = j;
    if (walked >= lookahead) return at;
  }
  // At the goal's cell, or unreached (hard mode): the goal itself.
  return goal_;
}

}  // namespace replan
