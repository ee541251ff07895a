#include "replan_core/planner/astar_footstep_planner.h"

#include <ompl/util/Time.h>

#include <cmath>
#include <queue>
#include <sstream>
#include <unordered_map>
#include <unordered_set>

#include "replan_core/crossing/crossing_rules.h"
#include "replan_core/planner/action_table.h"
#include "replan_core/planner/cost_to_go.h"

namespace replan {

bool AstarParameters::validate(std::string* error) const {
  std::ostringstream e;
  if (!(time_budget > 0.0 && time_budget <= 600.0))
    e << "astar time_budget " << time_budget << " not in (0, 600]";
  else if (!(heuristic_weight >= 1.0 && heuristic_weight <= 100.0))
    e << "astar heuristic_weight not in [1, 100]";
  else if (!(length_weight >= 0.0 && length_weight <= 100.0))
    e << "astar length_weight not in [0, 100]";
  else if (!(lattice_xy > 0.0 && lattice_xy <= 0.5))
    e << "astar lattice_xy not in (0, 0.5]";
  else if (!(lattice_yaw > 0.0 && lattice_yaw <= 1.0))
    e << "astar lattice_yaw not in (0, 1]";
  else if (!(crossing_step_cost >= 0.0 && crossing_step_cost <= 100.0))
    e << "astar crossing_step_cost not in [0, 100]";
  if (e.tellp() == 0) return true;
  if (error) *error = e.str();
  return false;
}

AstarFootstepPlanner::AstarFootstepPlanner(std::shared_ptr<const StepChecker> checker, const AstarParameters& params)
    : checker_(std::move(checker)),
      table_(std::make_shared<ActionTable>(*checker_, checker_->feetSeparation(), params.crossing_step_cost)),
      params_(params) {}

namespace {

struct Node {
  Footstep support;
  Pose2D mid;
  int parent = -1;
  int action = -1;  ///< from the parent; roots: the action that left the start stance
  int steps = 0;
  double step_cost = 0.0;
  double g = 0.0;
  double length = 0.0;
  bool checked = false;
  bool closed = false;
};

Pose2D midpoint(const Footstep& a, const Footstep& b) { return feetCentre(a, b); }

}  // namespace

PlanResult AstarFootstepPlanner::plan(const PlanRequest& request) const {
  const auto t0 = ompl::time::now();
  auto elapsed = [&] { return ompl::time::seconds(ompl::time::now() - t0); };
  PlanResult result;
  auto finish = [&](PlanStatus status, const std::string& message) {
    result.status = status;
    result.message = message;
    result.planning_time_ms = 1e3 * elapsed();
    return result;
  };
  if (!screenRequest(*checker_, request, &result)) return finish(result.status, result.message);
  const double sep = table_->separation();
  const Pose2D goal = request.goal;
  auto accepts = [&](const Pose2D& c) {
    return std::hypot(c.x - goal.x, c.y - goal.y) <= request.tolerance_xy &&
           std::abs(wrapAngle(c.yaw - goal.yaw)) <= request.tolerance_yaw;
  };
  // The RRT's cost-to-go field: metres still to walk round what blocks (straight-line without one).
  const std::shared_ptr<const CostToGo> field =
      buildCostToGo(*checker_, params_.field, feetCentre(request.left, request.right), goal);
  auto heuristic = [&](const Pose2D& c) {
    const double to_go = field ? field->value(c.position()) : std::hypot(c.x - goal.x, c.y - goal.y);
    const double d = to_go - request.tolerance_xy;
    // Steps still to take, and the length still to walk (the feet centre moves at least the remaining distance).
    // Not rounded up to whole steps: the plateaus of equal f would be searched breadth first.
    return (d > 0.0 ? d / table_->maxCentreAdvance() + params_.length_weight * d : 0.0) + 1.0;
  };
  auto key = [&](const Footstep& f) {
    const Pose2D c = stanceCentre(f, sep);
    const int64_t ix = static_cast<int64_t>(std::floor(c.x / params_.lattice_xy));
    const int64_t iy = static_cast<int64_t>(std::floor(c.y / params_.lattice_xy));
    const int64_t it = static_cast<int64_t>(std::floor((c.yaw + M_PI) / params_.lattice_yaw));
    return (((ix & 0xfffff) << 40) | ((iy & 0xfffff) << 20) | ((it & 0x7ffff) << 1)) |
           static_cast<int64_t>(f.side == Side::kRight);
  };

  std::vector<Node> nodes;
  std::unordered_map<int64_t, int> best;
  std::unordered_set<int64_t> closed_cells;
  using Entry = std::pair<double, int>;  // (f, node), smallest first
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
  for (const PlanStart& st : planStarts(*checker_, request)) {
    Node n;
    n.support = st.support;
    n.mid = midpoint(st.support, st.other);
    n.action = st.previous_action;
    n.checked = true;
    nodes.push_back(n);
    best[key(n.support)] = static_cast<int>(nodes.size()) - 1;
    open.emplace(heuristic(stanceCentre(n.support, sep)), static_cast<int>(nodes.size()) - 1);
  }
  const int n_actions = table_->size();
  while (!open.empty()) {
    if (elapsed() > params_.time_budget) return finish(PlanStatus::kTimeout, "no plan within the time budget");
    const int id = open.top().second;
    open.pop();
    if (nodes[id].closed) continue;
    if (!nodes[id].checked) {
      const Node& parent = nodes[nodes[id].parent];
      ++result.step_checks;
      nodes[id].checked = true;
      if (!checker_->checkStep(parent.support, parent.action, nodes[id].action).valid()) {
        nodes[id].closed = true;  // the lattice cell stays open for another, valid, way in
        best.erase(key(nodes[id].support));
        continue;
      }
    }
    nodes[id].closed = true;
    closed_cells.insert(key(nodes[id].support));
    ++result.iterations;
    const Node cur = nodes[id];
    const Pose2D centre = stanceCentre(cur.support, sep);
    if (std::hypot(centre.x - goal.x, centre.y - goal.y) <= request.tolerance_xy + 0.02) {
      for (int a : table_->closingActions(cur.support.side)) {
        const Footstep c = checker_->landing(cur.support, a);
        if (!accepts(midpoint(cur.support, c))) continue;
        ++result.step_checks;
        if (!checker_->checkStep(cur.support, cur.action, a).valid()) continue;
        std::vector<PlannedStep> steps = {PlannedStep{c, a}};
        for (int i = id; nodes[i].parent >= 0; i = nodes[i].parent) {
          steps.push_back({checker_->landing(nodes[nodes[i].parent].support, nodes[i].action), nodes[i].action});
        }
        result.steps.assign(steps.rbegin(), steps.rend());
        result.tree_size = nodes.size();
        result.path_length = footstepPathLength(request.left, request.right, result.steps);
        result.cost = cur.step_cost + table_->stepCost(a) + params_.length_weight * result.path_length;
        result.solutions = 1;
        result.first_solution_ms = result.best_solution_ms = 1e3 * elapsed();
        return finish(PlanStatus::kSolved, "");
      }
    }
    const double c = std::cos(cur.support.pose.yaw), sn = std::sin(cur.support.pose.yaw);
    const bool after_crossing = cur.action >= 0 && table_->isCrossing(cur.action);
    for (int a = 0; a < n_actions; ++a) {
      if ((after_crossing || table_->isCrossing(a)) && !checker_->crossingRules()->follows(cur.action, a)) continue;
      Node n;
      const Pose2D& rel = table_->relativeLanding(cur.support.side, a);
      n.support.side = otherSide(cur.support.side);
      n.support.pose = Pose2D(cur.support.pose.x + c * rel.x - sn * rel.y, cur.support.pose.y + sn * rel.x + c * rel.y,
                              wrapAngle(cur.support.pose.yaw + rel.yaw));
      if (!checker_->floorBounds().contains(n.support.pose.position())) continue;
      const int64_t k = key(n.support);
      if (closed_cells.count(k)) continue;  // no re-expansion (the weighted heuristic is not consistent anyway)
      n.mid = midpoint(cur.support, n.support);
      n.parent = id;
      n.action = a;
      n.steps = cur.steps + 1;
      n.length = cur.length + std::hypot(n.mid.x - cur.mid.x, n.mid.y - cur.mid.y);
      n.step_cost = cur.step_cost + table_->stepCost(a);
      n.g = n.step_cost + params_.length_weight * n.length;
      auto it = best.find(k);
      if (it != best.end() && nodes[it->second].g <= n.g) continue;
      nodes.push_back(n);
      const int nid = static_cast<int>(nodes.size()) - 1;
      best[k] = nid;
      open.emplace(n.g + params_.heuristic_weight * heuristic(stanceCentre(n.support, sep)), nid);
    }
  }
  result.tree_size = nodes.size();
  return finish(PlanStatus::kTimeout, "search space exhausted: no plan");
}

}  // namespace replan
