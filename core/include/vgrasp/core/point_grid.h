// A uniform grid of cells over a bounded box, holding point indices (compressed rows), for the
// radius queries of candidate generation: cheaper than a k-d tree when the points lie on a
// 3 mm lattice and every query wants thousands of them.
#pragma once

#include <Eigen/Core>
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
    const Eigen::Vector3i a = cell_of(c - Eigen::Vector3f::Constant(radius)).cwiseMax(0);
    const Eigen::Vector3i b =
        cell_of(c + Eigen::Vector3f::Constant(radius)).cwiseMin(n_ - Eigen::Vector3i::Ones());
    for (int z = a.z(); z <= b.z(); ++z)
      for (int y = a.y(); y <= b.y(); ++y) {
        const size_t row = (static_cast<size_t>(z) * n_.y() + y) * n_.x();
        for (uint32_t k = start_[row + a.x()]; k < start_[row + b.x() + 1]; ++k) {
          const uint32_t i = index_[k];
          if ((pts_[i] - c).squaredNorm() <= r2) f(i);
        }
      }
  }
  const std::vector<Eigen::Vector3f>& points() const { return pts_; }

 private:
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
