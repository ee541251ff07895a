/// @file
/// The planner's cost-to-go: a Dijkstra field over a 2D grid of stance centres, from the goal outwards.
///
/// The world is seen column by column (FieldRaster): the highest occupied point up to the body's top, and whether
/// a floor zone covers the cell. A column no higher than step_over_height is a bar the robot may step over: it costs
/// more to cross but never walls the field off. Taller columns and zones push the stance centre away: within
/// min_clearance a cell costs blocked_cost per metre (finite, so that the field still leads somewhere when the
/// inflation closes a gap the robot can pass), up to body_clearance the cost rises linearly from 1 to 3. The field
/// is a heuristic only: the swept-volume checks decide which steps are valid.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

namespace replan {

/// One column per cell over an axis-aligned box of the floor (map frame, cell (0, 0) at `origin`).
struct FieldRaster {
  Eigen::Vector2d origin = Eigen::Vector2d::Zero();  ///< m, corner of cell (0, 0)
  double cell = 0.1;                                 ///< m
  int nx = 0, ny = 0;
  std::vector<float> top;     ///< m, highest occupied point of the column below the body's top; 0 = free
  std::vector<uint8_t> zone;  ///< 1 where a floor zone touches the cell

  void resize(const Eigen::AlignedBox2d& box, double cell_size);
  int index(int ix, int iy) const { return iy * nx + ix; }
  bool inside(int ix, int iy) const { return ix >= 0 && iy >= 0 && ix < nx && iy < ny; }
  /// Cell of a point, clamped to the grid.
  void cellOf(const Eigen::Vector2d& p, int* ix, int* iy) const;
  Eigen::Vector2d centre(int ix, int iy) const { return origin + cell * Eigen::Vector2d(ix + 0.5, iy + 0.5); }
};

class OccupancyMap;
class FloorZones;

/// Fills a sized raster from the map's occupied cells between the floor and `body_top` (m) and from the zones.
void rasterizeWorld(const OccupancyMap& map, const FloorZones* zones, double body_top, FieldRaster* raster);

struct CostToGoOptions {
  double step_over_height = 0.20;  ///< m, columns up to this height are bars: crossed at bar_cost per m
  double bar_cost = 4.0;           ///< per m of bar column crossed
  double min_clearance = 0.12;     ///< m from a tall column (or a zone, zone_clearance) that costs blocked_cost
  double body_clearance = 0.30;    ///< m from a tall column beyond which a cell costs 1 per m
  double zone_clearance = 0.12;    ///< m from a zone cell that costs blocked_cost
  double blocked_cost = 50.0;      ///< per m within min_clearance
  bool hard = false;               ///< cells within min_clearance are impassable (the 2D reference path)
};

class CostToGo {
 public:
  explicit CostToGo(const CostToGoOptions& options = CostToGoOptions()) : options_(options) {}

  /// Computes the clearances and the Dijkstra field (16-connected) from `goal`. Replaces any previous field.
  void build(const FieldRaster& raster, const Eigen::Vector2d& goal);
  bool empty() const { return cost_.empty(); }
  /// Cost-weighted metres to the goal from `p` (bilinear between cell centres; beyond the grid, the distance to
  /// its edge is added). Infinite only in hard mode, where no path exists.
  double value(const Eigen::Vector2d& p) const;
  /// The point `lookahead` m (along the path) down the field from `p`, following the Dijkstra parents; the goal
  /// itself when it is nearer.
  Eigen::Vector2d descentPoint(const Eigen::Vector2d& p, double lookahead) const;
  /// Cost per metre of the cell holding `p` (1 in the open).
  double cellCost(const Eigen::Vector2d& p) const;
  const FieldRaster& raster() const { return raster_; }

 private:
  void computeCellCosts();
  void propagate(const Eigen::Vector2d& goal);
  double cellValue(int ix, int iy) const { return cost_[static_cast<size_t>(raster_.index(ix, iy))]; }

  CostToGoOptions options_;
  FieldRaster raster_;
  Eigen::Vector2d goal_ = Eigen::Vector2d::Zero();
  std::vector<float> step_cost_;  ///< per m, by cell (infinite: impassable, hard mode)
  std::vector<double> cost_;      ///< to the goal, by cell
  std::vector<int> parent_;       ///< next cell towards the goal, -1 at the goal or unreached
};

}  // namespace replan
