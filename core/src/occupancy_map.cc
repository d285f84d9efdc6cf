#include "vgrasp/core/occupancy_map.h"

#include <octomap/OcTree.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>
#include <unordered_set>

#include "vgrasp/core/atomic_file.h"
#include "vgrasp/core/error.h"

namespace vgrasp {

namespace {

// A set of voxel indices inside a bounded box: a dense bitmap (a 0.5 m cube at 3 mm is 4.6M
// voxels, 0.6 MB), so deduplicating millions of pattern points costs a bit test each.
class VoxelSet {
 public:
  VoxelSet(const Eigen::Vector3i& lo, const Eigen::Vector3i& hi)
      : lo_(lo), n_((hi - lo).array() + 1) {
    bits_.assign((static_cast<size_t>(n_.x()) * n_.y() * n_.z() + 63) / 64, 0);
  }
  // Returns true if newly inserted; false if present or outside the box.
  bool insert(const Eigen::Vector3i& k) {
    const Eigen::Vector3i q = k - lo_;
    if ((q.array() < 0).any() || (q.array() >= n_.array()).any()) return false;
    const size_t i = (static_cast<size_t>(q.z()) * n_.y() + q.y()) * n_.x() + q.x();
    const uint64_t m = uint64_t(1) << (i & 63);
    if (bits_[i >> 6] & m) return false;
    bits_[i >> 6] |= m;
    return true;
  }
  bool contains(const Eigen::Vector3i& k) const {
    const Eigen::Vector3i q = k - lo_;
    if ((q.array() < 0).any() || (q.array() >= n_.array()).any()) return false;
    const size_t i = (static_cast<size_t>(q.z()) * n_.y() + q.y()) * n_.x() + q.x();
    return bits_[i >> 6] >> (i & 63) & 1;
  }

 private:
  Eigen::Vector3i lo_, n_;
  std::vector<uint64_t> bits_;
};

}  // namespace

struct OccupancyMap::Impl {
  MapParams p;
  Workspace ws;
  octomap::OcTree tree;
  double inv;
  Eigen::Vector3i lo, hi;
  std::vector<Eigen::Vector3i> occ, fre;  // per-frame scratch, reused

  Impl(const MapParams& mp, const Workspace& w)
      : p(mp), ws(w), tree(mp.resolution), inv(1.0 / mp.resolution) {
    tree.setProbHit(p.prob_hit);
    tree.setProbMiss(p.prob_miss);
    tree.setClampingThresMin(p.clamp_min);
    tree.setClampingThresMax(p.clamp_max);
    lo = index(w.min.cast<float>());
    hi = index(w.max.cast<float>());
  }
  // Same rounding as OctoMap's coordToKey (floor(x / res)), without its +2^15 offset.
  Eigen::Vector3i index(const Eigen::Vector3f& x) const {
    return {static_cast<int>(std::floor(x.x() * inv)), static_cast<int>(std::floor(x.y() * inv)),
            static_cast<int>(std::floor(x.z() * inv))};
  }
  octomap::OcTreeKey key(const Eigen::Vector3i& i) const {
    const int off = 32768;  // OctoMap's tree_max_val at depth 16
    return octomap::OcTreeKey(static_cast<uint16_t>(i.x() + off),
                              static_cast<uint16_t>(i.y() + off),
                              static_cast<uint16_t>(i.z() + off));
  }
  void commit() {
    for (const auto& k : occ) tree.updateNode(key(k), true, true);
    for (const auto& k : fre) tree.updateNode(key(k), false, true);
    tree.updateInnerOccupancy();
  }
  Cloud leaves(bool occupied) const {
    Cloud c;
    for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
      // The paper's split (step III): 0.5 < p <= 1 mapped cloud, 0 <= p < 0.5 mapped v-cloud;
      // exactly 0.5 (OctoMap would call it occupied) is neither.
      const double pr = it->getOccupancy();
      if (occupied ? !(pr > 0.5) : !(pr < 0.5)) continue;
      const auto q = it.getCoordinate();
      c.points.emplace_back(q.x(), q.y(), q.z());
      c.camera.push_back(0);
      c.pixel.push_back(0);
    }
    return c;
  }
};

OccupancyMap::OccupancyMap(const MapParams& p, const Workspace& ws) {
  if (!(p.resolution >= 0.0005 && p.resolution <= 0.1))
    throw Error("occupancy map: resolution " + std::to_string(p.resolution) +
                " m out of range (0.0005..0.1)");
  if (!ws.min.allFinite() || !ws.max.allFinite() || (ws.max.array() <= ws.min.array()).any())
    throw Error("occupancy map: the workspace must be a finite, non-empty box");
  const Eigen::Vector3d ext = (ws.max - ws.min) / p.resolution;
  if (ext.prod() > 2e8)
    throw Error("occupancy map: workspace too large for the resolution (> 2e8 voxels)");
  if (!(p.prob_hit > 0.5 && p.prob_hit < 1 && p.prob_miss > 0 && p.prob_miss < 0.5))
    throw Error("occupancy map: expected 0.5 < prob_hit < 1 and 0 < prob_miss < 0.5");
  impl_ = std::make_unique<Impl>(p, ws);
}
OccupancyMap::~OccupancyMap() = default;

FrameInsertStats OccupancyMap::insert_frame(const Frame& f, const Patterns& patterns, double d) {
  validate(f, "frame '" + f.camera + "'");
  auto& I = *impl_;
  FrameInsertStats st;
  const std::vector<PointType> types = classify_points(f, d);
  VoxelSet occ(I.lo, I.hi), fre(I.lo, I.hi);
  I.occ.clear();
  I.fre.clear();
  // Occupied first: a voxel holding a cloud point of this frame is not free in this frame.
  const auto& K = f.K;
  const Eigen::Matrix3f R = f.T_world_cam.linear().cast<float>();
  const Eigen::Vector3f t = f.T_world_cam.translation().cast<float>();
  for (int v = 0; v < K.height; ++v)
    for (int u = 0; u < K.width; ++u) {
      const size_t i = static_cast<size_t>(v) * K.width + u;
      if (types[i] == PointType::Invalid || types[i] == PointType::Noise) continue;
      const float z = f.depth[i];
      const Eigen::Vector3f pw =
          R * Eigen::Vector3f(float((u - K.cx) / K.fx) * z, float((v - K.cy) / K.fy) * z, z) + t;
      if (!I.ws.contains(pw)) continue;
      ++st.cloud_points;
      const Eigen::Vector3i k = I.index(pw);
      if (occ.insert(k)) I.occ.push_back(k);
    }
  for_each_vcloud_point(f, types, patterns, I.ws, [&](const Eigen::Vector3f& q) {
    ++st.vcloud_points;
    const Eigen::Vector3i k = I.index(q);
    if (!occ.contains(k) && fre.insert(k)) I.fre.push_back(k);
  });
  st.occupied_voxels = I.occ.size();
  st.free_voxels = I.fre.size();
  I.commit();
  return st;
}

void OccupancyMap::insert(const std::vector<Eigen::Vector3f>& occupied,
                          const std::vector<Eigen::Vector3f>& free) {
  auto& I = *impl_;
  VoxelSet occ(I.lo, I.hi), fre(I.lo, I.hi);
  I.occ.clear();
  I.fre.clear();
  for (const auto& p : occupied)
    if (I.ws.contains(p) && occ.insert(I.index(p))) I.occ.push_back(I.index(p));
  for (const auto& p : free) {
    if (!I.ws.contains(p)) continue;
    const Eigen::Vector3i k = I.index(p);
    if (!occ.contains(k) && fre.insert(k)) I.fre.push_back(k);
  }
  I.commit();
}

OccupancyMap::State OccupancyMap::state(const Eigen::Vector3f& p) const {
  const double pr = probability(p);
  if (!(pr == pr)) return State::Unknown;
  return pr > 0.5 ? State::Occupied : pr < 0.5 ? State::Free : State::Unknown;
}

double OccupancyMap::probability(const Eigen::Vector3f& p) const {
  const auto& I = *impl_;
  if (!I.ws.contains(p)) return std::numeric_limits<double>::quiet_NaN();
  const octomap::OcTreeNode* n = I.tree.search(I.key(I.index(p)));
  return n ? n->getOccupancy() : std::numeric_limits<double>::quiet_NaN();
}

Cloud OccupancyMap::mapped_cloud() const { return impl_->leaves(true); }
Cloud OccupancyMap::mapped_vcloud() const { return impl_->leaves(false); }
size_t OccupancyMap::leaf_count() const { return impl_->tree.getNumLeafNodes(); }
double OccupancyMap::resolution() const { return impl_->p.resolution; }
const Workspace& OccupancyMap::workspace() const { return impl_->ws; }

void OccupancyMap::write_bt(const std::string& path) const {
  const std::string tmp = path + ".tmp";
  if (!impl_->tree.writeBinaryConst(tmp)) {
    std::filesystem::remove(tmp);
    throw Error(path + ": cannot write OctoMap .bt file");
  }
  commit_tmp(tmp, path);
}

double OccupancyMap::ray_insert_seconds(const Frame& f, const Workspace& ws, double resolution) {
  octomap::OcTree tree(resolution);
  octomap::Pointcloud pc;
  const Cloud c = frames_to_cloud({f}, ws);
  pc.reserve(c.size());
  for (const auto& p : c.points) pc.push_back(p.x(), p.y(), p.z());
  const Eigen::Vector3d o = f.T_world_cam.translation();
  const auto t0 = std::chrono::steady_clock::now();
  tree.insertPointCloud(pc, octomap::point3d(o.x(), o.y(), o.z()));
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace vgrasp
