#include "replan_core/swept_volume/swept_volume_set.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <type_traits>

namespace replan {

static_assert(std::is_trivially_copyable<VolumePiece>::value, "pieces are stored as raw bytes");
static_assert(std::is_trivially_copyable<VolumeNode>::value, "nodes are stored as raw bytes");

const char* toString(StepPhase p) { return p == StepPhase::kUp ? "up" : "down"; }

const char* toString(SweptVolumeStatus s) {
  switch (s) {
    case SweptVolumeStatus::kOk:
      return "ok";
    case SweptVolumeStatus::kCacheMiss:
      return "cache miss";
    case SweptVolumeStatus::kCacheCorrupt:
      return "cache corrupt";
    case SweptVolumeStatus::kIoError:
      return "i/o error";
    case SweptVolumeStatus::kBadParameters:
      return "bad parameters";
    case SweptVolumeStatus::kGaitFailed:
      return "gait failed";
    case SweptVolumeStatus::kEmptyActionSet:
      return "empty action set";
  }
  return "?";
}

bool SweptVolumeParameters::validate(std::string* error) const {
  auto fail = [&](const char* what) {
    if (error) *error = what;
    return false;
  };
  if (!(margin >= 0.0 && margin <= 0.2)) return fail("swept volume margin must lie in [0, 0.2] m");
  if (!(upper_body_margin >= 0.0 && upper_body_margin <= 0.2)) return fail("upper_body_margin must lie in [0, 0.2] m");
  if (!(sample_period >= 1e-4 && sample_period <= 0.005)) return fail("sample_period must lie in [0.1, 5] ms");
  if (!(piece_travel >= 0.005 && piece_travel <= 1.0)) return fail("piece_travel must lie in [0.005, 1] m");
  if (!(crossing_piece_travel >= 0.005 && crossing_piece_travel <= 1.0))
    return fail("crossing_piece_travel must lie in [0.005, 1] m");
  if (!(crossing_segment_length == 0.0 || (crossing_segment_length >= 0.02 && crossing_segment_length <= 1.0)))
    return fail("crossing_segment_length must be 0 or lie in [0.02, 1] m");
  if (!(fine_piece_travel == 0.0 || (fine_piece_travel >= 0.005 && fine_piece_travel <= 1.0)))
    return fail("fine_piece_travel must be 0 or lie in [0.005, 1] m");
  if (!(fine_segment_length == 0.0 || (fine_segment_length >= 0.02 && fine_segment_length <= 1.0)))
    return fail("fine_segment_length must be 0 or lie in [0.02, 1] m");
  if (!(fine_window_phase > 0.0 && fine_window_phase <= 2.0)) return fail("fine_window_phase must lie in (0, 2]");
  if (leaf_pieces < 1 || leaf_pieces > 64) return fail("leaf_pieces must lie in [1, 64]");
  if (threads < 1 || threads > 64) return fail("threads must lie in [1, 64]");
  return true;
}

void pieceCorners(const VolumePiece& p, Eigen::Vector3d corners[8]) {
  const Eigen::Matrix3d r = p.rotation();
  const Eigen::Vector3d c = p.centre(), h = p.halfExtents();
  for (int i = 0; i < 8; ++i)
    corners[i] = c + r * Eigen::Vector3d(i & 1 ? h.x() : -h.x(), i & 2 ? h.y() : -h.y(), i & 4 ? h.z() : -h.z());
}

double distanceOutside(const Eigen::Vector3d& point, const std::vector<const VolumePiece*>& pieces, double shrink) {
  double best = 1e9;
  for (const VolumePiece* piece : pieces) {
    const Eigen::Vector3d l = piece->rotation().transpose() * (point - piece->centre());
    const Eigen::Vector3d half = (piece->halfExtents().array() - shrink).max(0.0).matrix();
    best = std::min(best, (l.cwiseAbs() - half).cwiseMax(0.0).norm());
    if (best == 0.0) break;
  }
  return best;
}

size_t SweptVolumeSet::memoryUsage() const {
  size_t bytes = sizeof(*this);
  bytes += actions_.actions().capacity() * sizeof(FootstepAction) + actions_.poses().capacity() * sizeof(Pose2D);
  for (size_t i = 0; i < actions_.poses().size(); ++i)
    bytes += sizeof(std::vector<int>) + actions_.actionsAtPose(static_cast<int>(i)).capacity() * sizeof(int);
  bytes += (up_.capacity() + down_.capacity() + fine_up_.capacity() + fine_down_.capacity()) * sizeof(VolumeRange);
  bytes += nodes_.capacity() * sizeof(VolumeNode) + pieces_.capacity() * sizeof(VolumePiece);
  for (const auto& n : link_names_) bytes += sizeof(std::string) + n.capacity();
  return bytes;
}

void SweptVolumeSet::reset(const ActionSet& actions, const SweptVolumeParameters& params, uint64_t content_hash,
                           const std::vector<std::string>& link_names) {
  actions_ = actions;
  params_ = params;
  content_hash_ = content_hash;
  link_names_ = link_names;
  up_.assign(actions.poses().size(), VolumeRange());
  down_.assign(actions.size(), VolumeRange());
  fine_up_.assign(actions.poses().size(), VolumeRange());
  fine_down_.assign(actions.size(), VolumeRange());
  nodes_.clear();
  pieces_.clear();
}

int SweptVolumeSet::buildNode(std::vector<VolumePiece>* pieces, int begin, int end,
                              std::vector<VolumeNode>* nodes) const {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e30), hi = -lo;
  Eigen::Vector3d clo = lo, chi = hi;  // bounds of the piece centres, to choose the split axis
  float t_min = 1e30f;
  for (int i = begin; i < end; ++i) {
    const VolumePiece& p = (*pieces)[static_cast<size_t>(i)];
    const Eigen::Vector3d ext = p.rotation().cwiseAbs() * p.halfExtents();
    lo = lo.cwiseMin(p.centre() - ext);
    hi = hi.cwiseMax(p.centre() + ext);
    clo = clo.cwiseMin(p.centre());
    chi = chi.cwiseMax(p.centre());
    t_min = std::min(t_min, p.t_begin);
  }
  const int index = static_cast<int>(nodes->size());
  nodes->emplace_back();
  VolumeNode node;
  for (int d = 0; d < 3; ++d) {
    // Rounded outwards to float: the node must contain its pieces.
    node.c[d] = static_cast<float>(0.5 * (lo[d] + hi[d]));
    node.h[d] =
        std::nextafter(static_cast<float>(0.5 * (hi[d] - lo[d]) + std::abs(0.5 * (lo[d] + hi[d]) - node.c[d])), 1e30f) *
        1.0001f;
  }
  node.t_min = t_min;
  if (end - begin <= params_.leaf_pieces) {
    node.first_piece = begin;
    node.piece_count = end - begin;
  } else {
    int axis;
    (chi - clo).maxCoeff(&axis);
    const int mid = (begin + end) / 2;
    std::nth_element(pieces->begin() + begin, pieces->begin() + mid, pieces->begin() + end,
                     [axis](const VolumePiece& a, const VolumePiece& b) { return a.c[axis] < b.c[axis]; });
    node.left = buildNode(pieces, begin, mid, nodes);
    node.right = buildNode(pieces, mid, end, nodes);
  }
  (*nodes)[static_cast<size_t>(index)] = node;
  return index;
}

VolumeRange SweptVolumeSet::addVolume(std::vector<VolumePiece> pieces) {
  VolumeRange r;
  r.first_node = static_cast<uint32_t>(nodes_.size());
  r.first_piece = static_cast<uint32_t>(pieces_.size());
  r.piece_count = static_cast<uint32_t>(pieces.size());
  if (pieces.empty()) return r;
  std::vector<VolumeNode> nodes;
  buildNode(&pieces, 0, static_cast<int>(pieces.size()), &nodes);
  r.node_count = static_cast<uint32_t>(nodes.size());
  nodes_.insert(nodes_.end(), nodes.begin(), nodes.end());
  pieces_.insert(pieces_.end(), pieces.begin(), pieces.end());
  return r;
}

namespace {

constexpr char kMagic[8] = {'R', 'P', 'S', 'V', 'O', 'L', 0, 0};

template <typename T>
void put(std::ofstream& out, const T& v) {
  out.write(reinterpret_cast<const char*>(&v), sizeof(T));
}
template <typename T>
void putVector(std::ofstream& out, const std::vector<T>& v) {
  put(out, static_cast<uint64_t>(v.size()));
  if (!v.empty())
    out.write(reinterpret_cast<const char*>(v.data()), static_cast<std::streamsize>(v.size() * sizeof(T)));
}
template <typename T>
bool get(std::ifstream& in, T* v) {
  return static_cast<bool>(in.read(reinterpret_cast<char*>(v), sizeof(T)));
}
template <typename T>
bool getVector(std::ifstream& in, std::vector<T>* v, uint64_t max_size) {
  uint64_t n = 0;
  if (!get(in, &n) || n > max_size) return false;
  v->resize(n);
  return n == 0 ||
         static_cast<bool>(in.read(reinterpret_cast<char*>(v->data()), static_cast<std::streamsize>(n * sizeof(T))));
}

/// A volume's tree as addVolume() lays it out: children after their parent, leaves holding pieces of the volume,
/// no leaf deeper than kMaxTreeDepth.
bool validTree(const VolumeNode* nodes, int node_count, int piece_count) {
  std::vector<int> depth(static_cast<size_t>(node_count), -1);
  if (node_count > 0) depth[0] = 0;
  for (int i = 0; i < node_count; ++i) {
    const VolumeNode& n = nodes[i];
    if (depth[static_cast<size_t>(i)] < 0) return false;  // not reached from the root
    if (n.left < 0 && n.right < 0) {
      if (n.first_piece < 0 || n.piece_count < 0 || n.first_piece > piece_count - n.piece_count) return false;
      continue;
    }
    if (depth[static_cast<size_t>(i)] >= SweptVolumeSet::kMaxTreeDepth) return false;
    for (const int c : {n.left, n.right}) {
      if (c <= i || c >= node_count || depth[static_cast<size_t>(c)] >= 0) return false;
      depth[static_cast<size_t>(c)] = depth[static_cast<size_t>(i)] + 1;
    }
  }
  return true;
}

struct StoredAction {
  int32_t pose_index, apex_level;
};

}  // namespace

SweptVolumeStatus SweptVolumeSet::save(const std::string& path, std::string* error) const {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) {
      if (error) *error = "cannot write " + tmp;
      return SweptVolumeStatus::kIoError;
    }
    out.write(kMagic, sizeof(kMagic));
    put(out, kFormatVersion);
    put(out, static_cast<uint32_t>(sizeof(VolumePiece)));
    put(out, static_cast<uint32_t>(sizeof(VolumeNode)));
    put(out, content_hash_);
    put(out, params_);
    putVector(out, actions_.poses());
    putVector(out, actions_.apexLevels());
    std::vector<StoredAction> acts;
    for (const auto& a : actions_.actions()) acts.push_back({a.pose_index, a.apex_level});
    putVector(out, acts);
    putVector(out, actions_.poseKinds());
    put(out, actions_.crossingRule());
    put(out, static_cast<uint64_t>(link_names_.size()));
    for (const auto& n : link_names_) {
      put(out, static_cast<uint32_t>(n.size()));
      out.write(n.data(), static_cast<std::streamsize>(n.size()));
    }
    putVector(out, up_);
    putVector(out, down_);
    putVector(out, fine_up_);
    putVector(out, fine_down_);
    putVector(out, nodes_);
    putVector(out, pieces_);
    put(out, content_hash_);  // trailer: a truncated file never parses
    if (!out.flush()) {
      if (error) *error = "write failed: " + tmp;
      return SweptVolumeStatus::kIoError;
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    if (error) *error = "cannot rename " + tmp + " to " + path;
    return SweptVolumeStatus::kIoError;
  }
  return SweptVolumeStatus::kOk;
}

SweptVolumeStatus SweptVolumeSet::load(const std::string& path, uint64_t expected_hash, SweptVolumeSet* set,
                                       std::string* error) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    if (error) *error = "no cache file " + path;
    return SweptVolumeStatus::kCacheMiss;
  }
  auto corrupt = [&](const char* why) {
    if (error) *error = path + ": " + why;
    return SweptVolumeStatus::kCacheCorrupt;
  };
  char magic[8];
  uint32_t version = 0, piece_size = 0, node_size = 0;
  uint64_t hash = 0;
  if (!in.read(magic, sizeof(magic)) || std::memcmp(magic, kMagic, sizeof(kMagic)) != 0) return corrupt("bad magic");
  if (!get(in, &version) || version != kFormatVersion) return corrupt("other format version");
  if (!get(in, &piece_size) || piece_size != sizeof(VolumePiece) || !get(in, &node_size) ||
      node_size != sizeof(VolumeNode))
    return corrupt("other record layout");
  if (!get(in, &hash) || hash != expected_hash) return corrupt("content hash differs");
  SweptVolumeSet s;
  s.content_hash_ = hash;
  std::vector<Pose2D> poses;
  std::vector<double> apex;
  std::vector<StoredAction> acts;
  const uint64_t kMax = 1ull << 28;
  if (!get(in, &s.params_) || !getVector(in, &poses, kMax) || !getVector(in, &apex, 64) || !getVector(in, &acts, kMax))
    return corrupt("truncated action set");
  std::vector<std::pair<int, int>> pairs;
  for (const auto& a : acts) {
    if (a.pose_index < 0 || a.pose_index >= static_cast<int>(poses.size()) || a.apex_level < 0 ||
        a.apex_level >= static_cast<int>(apex.size()))
      return corrupt("action index out of range");
    pairs.emplace_back(a.pose_index, a.apex_level);
  }
  std::vector<ActionKind> kinds;
  CrossingRule rule;
  if (!getVector(in, &kinds, kMax) || kinds.size() != poses.size() || !get(in, &rule))
    return corrupt("truncated action kinds");
  for (ActionKind k : kinds)
    if (k != ActionKind::kRegular && k != ActionKind::kCrossingLead && k != ActionKind::kCrossingTrail &&
        k != ActionKind::kCrossingPrep)
      return corrupt("unknown action kind");
  if (!std::isfinite(rule.from_x_min) || !std::isfinite(rule.from_x_max) || !std::isfinite(rule.y_min) ||
      !std::isfinite(rule.y_max) || !std::isfinite(rule.yaw_max) || !std::isfinite(rule.after_trail_x_min))
    return corrupt("non-finite crossing rule");
  s.actions_ = ActionSet::fromPoses(poses, apex, pairs, kinds, rule);
  uint64_t n_links = 0;
  if (!get(in, &n_links) || n_links > 4096) return corrupt("bad link table");
  for (uint64_t i = 0; i < n_links; ++i) {
    uint32_t len = 0;
    if (!get(in, &len) || len > 1024) return corrupt("bad link name");
    std::string name(len, '\0');
    if (!in.read(&name[0], len)) return corrupt("truncated link name");
    s.link_names_.push_back(name);
  }
  uint64_t trailer = 0;
  if (!getVector(in, &s.up_, kMax) || !getVector(in, &s.down_, kMax) || !getVector(in, &s.fine_up_, kMax) ||
      !getVector(in, &s.fine_down_, kMax) || !getVector(in, &s.nodes_, kMax) || !getVector(in, &s.pieces_, kMax) ||
      !get(in, &trailer) || trailer != hash)
    return corrupt("truncated volumes");
  if (s.up_.size() != poses.size() || s.down_.size() != acts.size() || s.fine_up_.size() != poses.size() ||
      s.fine_down_.size() != acts.size())
    return corrupt("volume count mismatch");
  for (const auto* ranges : {&s.up_, &s.down_, &s.fine_up_, &s.fine_down_})
    for (const auto& r : *ranges) {
      if (r.first_node + static_cast<uint64_t>(r.node_count) > s.nodes_.size() ||
          r.first_piece + static_cast<uint64_t>(r.piece_count) > s.pieces_.size())
        return corrupt("volume range out of bounds");
      if ((r.node_count == 0) != (r.piece_count == 0) ||
          !validTree(s.nodes_.data() + r.first_node, static_cast<int>(r.node_count), static_cast<int>(r.piece_count)))
        return corrupt("malformed volume tree");
    }
  *set = std::move(s);
  return SweptVolumeStatus::kOk;
}

}  // namespace replan
