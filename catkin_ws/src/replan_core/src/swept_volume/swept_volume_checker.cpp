#include "replan_core/swept_volume/swept_volume_checker.h"

#include <fcl/geometry/shape/box.h>
#include <fcl/narrowphase/collision.h>

namespace replan {

const char* toString(StepCheck c) {
  switch (c) {
    case StepCheck::kFree:
      return "free";
    case StepCheck::kCollision:
      return "collision";
    case StepCheck::kUnknownAction:
      return "unknown action";
    case StepCheck::kNonFinitePose:
      return "non-finite pose";
  }
  return "?";
}

namespace {

// Volumes are stored for a left swing (support = right foot). A right swing is their mirror image in the
// support frame's xz plane: y -> -y, which maps a rotation R to M R M (M = diag(1, -1, 1)).
Eigen::Vector3d mirrored(const Eigen::Vector3d& v, bool mirror) {
  return mirror ? Eigen::Vector3d(v.x(), -v.y(), v.z()) : v;
}
Eigen::Matrix3d mirrored(const Eigen::Matrix3d& r, bool mirror) {
  if (!mirror) return r;
  const Eigen::Matrix3d m = Eigen::Vector3d(1, -1, 1).asDiagonal();
  return m * r * m;
}

/// An oriented box prepared for separating-axis tests against axis-aligned octree nodes.
struct QueryBox {
  Eigen::Vector3d c, h, ext;  ///< centre, half extents (box axes), half extents of its world AABB
  Eigen::Matrix3d r, abs_r;   ///< box axes as columns
  Eigen::Vector3d lo, hi;     ///< world AABB, inflated by kEps
};

/// Rounding allowance (m): every test below errs towards an overlap by this much, never towards a miss.
constexpr double kEps = 1e-6;

QueryBox queryBox(const Eigen::Isometry3d& pose, const Eigen::Vector3d& half) {
  QueryBox b;
  b.c = pose.translation();
  b.h = half;
  b.r = pose.linear();
  b.abs_r = b.r.cwiseAbs();
  b.ext = b.abs_r * half;
  b.lo = b.c - b.ext - Eigen::Vector3d::Constant(kEps);
  b.hi = b.c + b.ext + Eigen::Vector3d::Constant(kEps);
  return b;
}

/// Separating-axis test of the box against the node [lo, hi], inflated by kEps so that rounding can only make it
/// report an overlap, never hide one. `exact`: all 15 axes; otherwise the 6 face axes, which may report an overlap
/// where an edge axis separates (enough to steer the search through inner nodes, whose leaves are tested exactly).
bool overlaps(const QueryBox& b, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, bool exact = true) {
  // A node holding the box centre overlaps it: the test that decides the large nodes near the root.
  if ((b.c.array() >= lo.array()).all() && (b.c.array() <= hi.array()).all()) return true;
  const Eigen::Vector3d e = 0.5 * (hi - lo) + Eigen::Vector3d::Constant(kEps);
  const Eigen::Vector3d t = b.c - 0.5 * (lo + hi);
  if (((t.cwiseAbs() - e - b.ext).array() > 0.0).any()) return false;  // world axes
  const Eigen::Vector3d tl = b.r.transpose() * t;                      // box axes
  for (int j = 0; j < 3; ++j)
    if (std::abs(tl[j]) > b.h[j] + e.dot(b.abs_r.col(j))) return false;
  if (!exact) return true;
  for (int i = 0; i < 3; ++i)  // world axis i x box axis j
    for (int j = 0; j < 3; ++j) {
      const int i1 = (i + 1) % 3, i2 = (i + 2) % 3, j1 = (j + 1) % 3, j2 = (j + 2) % 3;
      const double ra = e[i1] * b.abs_r(i2, j) + e[i2] * b.abs_r(i1, j);
      const double rb = b.h[j1] * b.abs_r(i, j2) + b.h[j2] * b.abs_r(i, j1);
      if (std::abs(t[i2] * b.r(i1, j) - t[i1] * b.r(i2, j)) > ra + rb + kEps) return false;
    }
  return true;
}

/// Bit d of the result is set when the box's AABB reaches below (`upper` false) or above (`upper` true) the
/// node's mid plane on axis d.
unsigned reachMask(const QueryBox& b, const Eigen::Vector3d& mid, bool upper) {
  unsigned m = 0;
  for (int d = 0; d < 3; ++d)
    if (upper ? b.hi[d] >= mid[d] : b.lo[d] <= mid[d]) m |= 1u << d;
  return m;
}

/// True when the box may touch an occupied cell below the inner node [lo, hi]: walks the octree like FCL's shape
/// query (free branches skipped, occupied leaves tested) with cheaper tests, entering only the children the box's
/// AABB reaches. Only a `true` is passed on to fcl::collide.
bool walk(const fcl::OcTree<double>& tree, const fcl::OcTree<double>::OcTreeNode* node, const Eigen::Vector3d& lo,
          const Eigen::Vector3d& hi, const QueryBox& b) {
  const Eigen::Vector3d mid = 0.5 * (lo + hi);
  const unsigned below = reachMask(b, mid, false), above = reachMask(b, mid, true);
  for (unsigned i = 0; i < 8; ++i) {
    // Child i lies above the mid plane on the axes whose bit is set in i.
    if (((i & above) | (~i & 7u & below)) != 7u) continue;
    if (!tree.nodeChildExists(node, i)) continue;
    const auto* child = tree.getNodeChild(node, i);
    if (tree.isNodeFree(child)) continue;
    Eigen::Vector3d clo = lo, chi = mid;
    for (int d = 0; d < 3; ++d)
      if (i & (1u << d)) {
        clo[d] = mid[d];
        chi[d] = hi[d];
      }
    if (tree.nodeHasChildren(child) ? overlaps(b, clo, chi, false) && walk(tree, child, clo, chi, b)
                                    : tree.isNodeOccupied(child) && overlaps(b, clo, chi))
      return true;
  }
  return false;
}

/// A non-free octree node with its bounds.
struct Cell {
  const fcl::OcTree<double>::OcTreeNode* node;
  Eigen::Vector3d lo, hi;
};

/// At most this many disjoint octree nodes at least as large as a box's AABB can meet it: each holds one of its
/// corners. Such a set of nodes (a cover) stands in for the octree root in the searches of that box and of the
/// smaller boxes inside it.
constexpr int kMaxCover = 8;

bool reaches(const QueryBox& b, const Cell& c) {
  return (b.lo.array() <= c.hi.array()).all() && (b.hi.array() >= c.lo.array()).all();
}

/// Refines `from` (a cover of every occupied cell in the AABB of a box holding this one) into a cover of the
/// occupied cells in this box's AABB: nodes it does not reach are dropped, and nodes twice its size or more are
/// replaced by their non-free children that it reaches. Returns the number of nodes in `to`; 0 when nothing
/// occupied lies in the AABB.
int cover(const fcl::OcTree<double>& tree, const Cell* from, int n_from, const QueryBox& b, Cell* to) {
  int n = 0;
  for (int i = 0; i < n_from; ++i)
    if (reaches(b, from[i])) to[n++] = from[i];
  const double split_size = 4.0 * b.ext.maxCoeff();
  for (int j = 0; j < n;) {
    const Cell c = to[j];
    if (c.hi.x() - c.lo.x() < split_size || !tree.nodeHasChildren(c.node)) {
      ++j;
      continue;
    }
    Cell children[8];
    int k = 0;
    const Eigen::Vector3d mid = 0.5 * (c.lo + c.hi);
    for (unsigned i = 0; i < 8; ++i) {
      if (!tree.nodeChildExists(c.node, i)) continue;
      const auto* child = tree.getNodeChild(c.node, i);
      if (tree.isNodeFree(child)) continue;
      Cell cc{child, c.lo, mid};
      for (int d = 0; d < 3; ++d)
        if (i & (1u << d)) {
          cc.lo[d] = mid[d];
          cc.hi[d] = c.hi[d];
        }
      if (reaches(b, cc)) children[k++] = cc;
    }
    if (n - 1 + k > kMaxCover) {  // only on ties at node boundaries: keep the node itself
      ++j;
      continue;
    }
    // The children replace the node; they are examined in turn (j stays).
    to[j] = to[n - 1];
    --n;
    for (int i = 0; i < k; ++i) to[n++] = children[i];
  }
  return n;
}

/// True when the box may touch an occupied cell. `from` covers every occupied cell in the box's AABB, and so does
/// `to` on return (`n_to` nodes): the searches of smaller boxes inside this one start there.
bool mayTouchOccupied(const fcl::OcTree<double>& tree, const Cell* from, int n_from, const QueryBox& b, Cell* to,
                      int* n_to) {
  *n_to = cover(tree, from, n_from, b, to);
  for (int i = 0; i < *n_to; ++i) {
    const Cell& c = to[i];
    if (tree.nodeHasChildren(c.node) ? walk(tree, c.node, c.lo, c.hi, b)
                                     : tree.isNodeOccupied(c.node) && overlaps(b, c.lo, c.hi))
      return true;
  }
  return false;
}

}  // namespace

SweptVolumeChecker::SweptVolumeChecker(std::shared_ptr<const SweptVolumeSet> set,
                                       std::shared_ptr<const fcl::OcTree<double>> tree)
    : set_(std::move(set)), tree_(std::move(tree)) {}

bool SweptVolumeChecker::pieceCollides(const Eigen::Isometry3d& pose, const Eigen::Vector3d& half) const {
  ++counters_.fcl_queries;
  const fcl::Box<double> box(2.0 * half);
  fcl::CollisionRequest<double> request;  // one contact, no cost, no contact points: the fastest query
  fcl::CollisionResult<double> result;
  fcl::collide(&box, pose, tree_.get(), fcl::Transform3d::Identity(), request, result);
  return result.isCollision();
}

bool SweptVolumeChecker::volumeCollides(const VolumeRange& range, const Eigen::Isometry3d& support, bool mirror,
                                        int* piece) const {
  if (range.node_count == 0) return false;
  const auto* root = tree_->getRoot();
  if (!root || tree_->isNodeFree(root)) return false;
  const fcl::AABB<double> bv = tree_->getRootBV();
  const VolumeNode* nodes = set_->nodes().data() + range.first_node;
  const VolumePiece* pieces = set_->pieces().data() + range.first_piece;
  // Depth-first over the volume's tree. Each entry refers to the cover of its parent's box in `covers`, where the
  // cover of a popped entry's box goes right after its parent's: the covers of finished subtrees are overwritten.
  // The stack never holds more than depth + 1 entries, and the covers of the boxes on the way down to a leaf plus
  // one piece's fill depth + 2 slots of kMaxCover (the root's cover is a single node).
  constexpr int kDepth = SweptVolumeSet::kMaxTreeDepth;
  struct Entry {
    int node, first_cell, cells;
  };
  Entry stack[kDepth + 2];
  Cell covers[(kDepth + 3) * kMaxCover];
  covers[0] = Cell{root, bv.min_, bv.max_};
  int top = 0;
  stack[top++] = {0, 0, 1};
  int best = -1;
  float best_t = 1e30f;
  while (top > 0) {
    const Entry e = stack[--top];
    const VolumeNode& n = nodes[e.node];
    if (n.t_min >= best_t) continue;  // cannot hold an earlier collision than the one found
    Eigen::Isometry3d pose = support;
    pose.translation() = support * mirrored(n.centre(), mirror);
    // Tree nodes only steer the search: the separating-axis walk suffices. A piece's answer is FCL's.
    Cell* cells = covers + e.first_cell + e.cells;
    int n_cells = 0;
    if (!mayTouchOccupied(*tree_, covers + e.first_cell, e.cells, queryBox(pose, n.halfExtents()), cells, &n_cells))
      continue;
    if (n.left < 0) {
      for (int i = n.first_piece; i < n.first_piece + n.piece_count; ++i) {
        const VolumePiece& p = pieces[i];
        if (p.t_begin >= best_t) continue;
        Eigen::Isometry3d pp = Eigen::Isometry3d::Identity();
        pp.linear() = support.linear() * mirrored(p.rotation(), mirror);
        pp.translation() = support * mirrored(p.centre(), mirror);
        int n_piece_cells = 0;
        if (mayTouchOccupied(*tree_, cells, n_cells, queryBox(pp, p.halfExtents()), cells + n_cells, &n_piece_cells) &&
            pieceCollides(pp, p.halfExtents())) {
          best = i;
          best_t = p.t_begin;
          if (!piece) return true;  // the caller only asks whether: the first collision found answers
        }
      }
    } else {
      // Earlier subtree on top, so that the first collision found tends to be the earliest.
      const bool left_first = nodes[n.left].t_min <= nodes[n.right].t_min;
      const int first = e.first_cell + e.cells;
      stack[top++] = {left_first ? n.right : n.left, first, n_cells};
      stack[top++] = {left_first ? n.left : n.right, first, n_cells};
    }
  }
  if (best >= 0 && piece) *piece = best;
  return best >= 0;
}

bool SweptVolumeChecker::halfCollides(const VolumeRange& coarse, const VolumeRange& fine,
                                      const Eigen::Isometry3d& support, bool mirror, int* piece) const {
  const bool refines = refine_ && fine.piece_count > 0;
  int local = -1;
  // The coarse volume's earliest piece is only wanted when it answers alone.
  if (!volumeCollides(coarse, support, mirror, refines || !piece ? nullptr : &local)) return false;
  if (!refines) {
    if (piece) *piece = static_cast<int>(coarse.first_piece) + local;
    return true;
  }
  ++counters_.refinements;
  if (!volumeCollides(fine, support, mirror, piece ? &local : nullptr)) {
    ++counters_.refined_free;
    return false;
  }
  if (piece) *piece = static_cast<int>(fine.first_piece) + local;
  return true;
}

PieceHit SweptVolumeChecker::worldPiece(const VolumePiece& p, const Eigen::Isometry3d& support, bool mirror) const {
  PieceHit h;
  h.phase = p.phase;
  h.link = p.link >= 0 && p.link < static_cast<int>(set_->linkNames().size()) ? set_->linkNames()[p.link] : "";
  h.t_begin = p.t_begin;
  h.t_end = p.t_end;
  h.pose.linear() = support.linear() * mirrored(p.rotation(), mirror);
  h.pose.translation() = support * mirrored(p.centre(), mirror);
  h.half_extents = p.halfExtents();
  return h;
}

StepCheck SweptVolumeChecker::check(const Pose2D& support, Side support_side, int previous_action, int action,
                                    PieceHit* hit) const {
  const ActionSet& actions = set_->actions();
  if (!actions.valid(action) || !actions.valid(previous_action)) return StepCheck::kUnknownAction;
  if (!support.isFinite()) return StepCheck::kNonFinitePose;
  ++counters_.checks;
  const Eigen::Isometry3d s = support.toIsometry(0.0);
  const bool mirror = support_side == Side::kLeft;
  const int pose = actions.action(previous_action).pose_index;
  int piece = -1;
  int* want = hit ? &piece : nullptr;  // without `hit`, stop at the first colliding piece rather than the earliest
  // The up half comes first in time: a collision there is the earliest. A crossing prep's or lead's own volume holds
  // its whole swing; the stance's up volume (regular next steps) is not its motion.
  const bool own_lift_off = actions.ownsLiftOff(action);
  if ((!own_lift_off && halfCollides(set_->upVolume(pose), set_->fineUpVolume(pose), s, mirror, want)) ||
      halfCollides(set_->downVolume(action), set_->fineDownVolume(action), s, mirror, want)) {
    ++counters_.collisions;
    if (hit) *hit = worldPiece(set_->pieces()[static_cast<size_t>(piece)], s, mirror);
    return StepCheck::kCollision;
  }
  return StepCheck::kFree;
}

StepCheck SweptVolumeChecker::checkLiftOff(const Pose2D& support, Side support_side, int previous_action) const {
  const ActionSet& actions = set_->actions();
  if (!actions.valid(previous_action)) return StepCheck::kUnknownAction;
  if (!support.isFinite()) return StepCheck::kNonFinitePose;
  ++counters_.checks;
  const int pose = actions.action(previous_action).pose_index;
  if (!halfCollides(set_->upVolume(pose), set_->fineUpVolume(pose), support.toIsometry(0.0),
                    support_side == Side::kLeft, nullptr))
    return StepCheck::kFree;
  ++counters_.collisions;
  return StepCheck::kCollision;
}

StepCheck SweptVolumeChecker::checkLanding(const Pose2D& support, Side support_side, int action) const {
  const ActionSet& actions = set_->actions();
  if (!actions.valid(action)) return StepCheck::kUnknownAction;
  if (!support.isFinite()) return StepCheck::kNonFinitePose;
  ++counters_.checks;
  if (!halfCollides(set_->downVolume(action), set_->fineDownVolume(action), support.toIsometry(0.0),
                    support_side == Side::kLeft, nullptr))
    return StepCheck::kFree;
  ++counters_.collisions;
  return StepCheck::kCollision;
}

bool SweptVolumeChecker::collides(const VolumeRange& volume, const Pose2D& support, Side support_side) const {
  if (!support.isFinite()) return true;
  return volumeCollides(volume, support.toIsometry(0.0), support_side == Side::kLeft, nullptr);
}

bool SweptVolumeChecker::stepVolumes(int previous_action, int action, const VolumeRange** up,
                                     const VolumeRange** down) const {
  static const VolumeRange kNone;
  const ActionSet& actions = set_->actions();
  if (!actions.valid(action) || !actions.valid(previous_action)) return false;
  *up = actions.ownsLiftOff(action) ? &kNone : &set_->upVolume(actions.action(previous_action).pose_index);
  *down = &set_->downVolume(action);
  return true;
}

void SweptVolumeChecker::fineStepVolumes(int previous_action, int action, const VolumeRange** up,
                                         const VolumeRange** down) const {
  static const VolumeRange kNone;
  const ActionSet& actions = set_->actions();
  *up = actions.ownsLiftOff(action) ? &kNone : &set_->fineUpVolume(actions.action(previous_action).pose_index);
  *down = &set_->fineDownVolume(action);
}

bool SweptVolumeChecker::anyPiece(const VolumeRange& range, const Eigen::Isometry3d& support, bool mirror,
                                  const PieceTest& test) const {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  for (uint32_t i = 0; i < range.piece_count; ++i) {
    const VolumePiece& p = set_->pieces()[range.first_piece + i];
    pose.linear() = support.linear() * mirrored(p.rotation(), mirror);
    pose.translation() = support * mirrored(p.centre(), mirror);
    if (test.touches(pose, p.halfExtents(), p.t_begin, p.t_end)) return true;
  }
  return false;
}

bool SweptVolumeChecker::anyStepPiece(const Pose2D& support, Side support_side, int previous_action, int action,
                                      const PieceTest& test) const {
  const VolumeRange *up = nullptr, *down = nullptr, *fine_up = nullptr, *fine_down = nullptr;
  if (!support.isFinite() || !stepVolumes(previous_action, action, &up, &down)) return false;
  fineStepVolumes(previous_action, action, &fine_up, &fine_down);
  const Eigen::Isometry3d s = support.toIsometry(0.0);
  const bool mirror = support_side == Side::kLeft;
  // As in check(): a half the coarse volume meets is decided by its fine volume, when it has one.
  for (const auto& [coarse, fine] : {std::make_pair(up, fine_up), std::make_pair(down, fine_down)})
    if (anyPiece(*coarse, s, mirror, test) && (!refine_ || fine->piece_count == 0 || anyPiece(*fine, s, mirror, test)))
      return true;
  return false;
}

void SweptVolumeChecker::stepPieces(const Pose2D& support, Side support_side, int previous_action, int action,
                                    std::vector<PieceHit>* out) const {
  out->clear();
  const VolumeRange *up = nullptr, *down = nullptr;
  if (!support.isFinite() || !stepVolumes(previous_action, action, &up, &down)) return;
  const Eigen::Isometry3d s = support.toIsometry(0.0);
  const bool mirror = support_side == Side::kLeft;
  for (const VolumeRange* r : {up, down})
    for (uint32_t i = 0; i < r->piece_count; ++i)
      out->push_back(worldPiece(set_->pieces()[r->first_piece + i], s, mirror));
}

}  // namespace replan
