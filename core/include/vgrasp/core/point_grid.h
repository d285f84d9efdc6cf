// A uniform grid of cells over a bounded box, holding point indices (compressed rows), for the
// radius queries of candidate generation: cheaper than a k-d tree when the points lie on a
// 3 mm lattice and every query wants thousands of them.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <vector>

#include "vgrasp/core/cloud.h"

namespace vgrasp {

class PointGrid {
 public:
  PointGrid(const std::vector<Eigen::Vector3f>& points, const Workspace& box, double cell);

  // Calls f(index) for every point within `radius` of `c`.
  template <typename F>
  void radius(const Eigen::Vector3f& c, float radius, F&& f) const {
    const float r2 = radius * radius;
    Eigen::Vector3i a, b;
    cell_box(c, radius, a, b);
    for (int z = a.z(); z <= b.z(); ++z)
      for (int y = a.y(); y <= b.y(); ++y) {
        const size_t row = (static_cast<size_t>(z) * n_.y() + y) * n_.x();
        for (uint32_t k = start_[row + a.x()]; k < start_[row + b.x() + 1]; ++k) {
          const uint32_t i = index_[k];
          if ((pts_[i] - c).squaredNorm() <= r2) f(i);
        }
      }
  }
  // Calls f(index) for every point within `radius` of `c` and within `half` of the plane through
  // `c` normal to the unit vector `axis`; cells wholly outside the slab are skipped.
  template <typename F>
  void slab(const Eigen::Vector3f& c, float radius, const Eigen::Vector3f& axis, float half,
            F&& f) const {
    const float r2 = radius * radius;
    const float cell = 1.f / inv_, margin = half + 0.8661f * cell;  // half the cell diagonal
    Eigen::Vector3i a, b;
    cell_box(c, radius, a, b);
    for (int z = a.z(); z <= b.z(); ++z)
      for (int y = a.y(); y <= b.y(); ++y) {
        const size_t row = (static_cast<size_t>(z) * n_.y() + y) * n_.x();
        // Along this row of cells the signed distance to the plane is linear in x: find the
        // x range whose cells can touch the slab.
        const Eigen::Vector3f c0 =
            lo_ + Eigen::Vector3f((a.x() + 0.5f) * cell, (y + 0.5f) * cell, (z + 0.5f) * cell);
        const float d0 = (c0 - c).dot(axis), dd = cell * axis.x();
        int x0 = a.x(), x1 = b.x();
        if (std::fabs(dd) > 1e-9f) {
          const float t_lo = (-margin - d0) / dd, t_hi = (margin - d0) / dd;
          x0 = std::max(x0, a.x() + static_cast<int>(std::floor(std::min(t_lo, t_hi))));
          x1 = std::min(x1, a.x() + static_cast<int>(std::ceil(std::max(t_lo, t_hi))));
        } else if (std::fabs(d0) > margin) {
          continue;
        }
        if (x0 > x1) continue;
        for (uint32_t k = start_[row + x0]; k < start_[row + x1 + 1]; ++k) {
          const uint32_t i = index_[k];
          const Eigen::Vector3f d = pts_[i] - c;
          if (d.squaredNorm() <= r2 && std::fabs(d.dot(axis)) <= half) f(i);
        }
      }
  }
  const std::vector<Eigen::Vector3f>& points() const { return pts_; }

 private:
  // The range of cells [a, b] (clamped to the grid) that a sphere of `radius` about `c` touches.
  void cell_box(const Eigen::Vector3f& c, float radius, Eigen::Vector3i& a,
                Eigen::Vector3i& b) const {
    a = cell_of(c - Eigen::Vector3f::Constant(radius)).cwiseMax(0);
    b = cell_of(c + Eigen::Vector3f::Constant(radius)).cwiseMin(n_ - Eigen::Vector3i::Ones());
  }
  Eigen::Vector3i cell_of(const Eigen::Vector3f& p) const {
    return ((p - lo_) * inv_).array().floor().cast<int>();
  }
  std::vector<Eigen::Vector3f> pts_;
  Eigen::Vector3f lo_;
  float inv_;
  Eigen::Vector3i n_;
  std::vector<uint32_t> start_;  // per cell (x fastest), plus one: offsets into index_
  std::vector<uint32_t> index_;
};

}  // namespace vgrasp
