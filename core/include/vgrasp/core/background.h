// The empty field as seen by the cameras (the reference observation of eq. 3), as a set of
// occupied cells: lets step IV skip samples on the background — a pillar or a step edge fits
// between the KG-2's fingers but can never be removed. An extension beyond the paper, off by
// default (the paper samples the whole mapped cloud, §2.1 IV); `--skip-background` turns it on.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <unordered_set>
#include <vector>

#include "vgrasp/core/cloud.h"
#include "vgrasp/core/frame.h"

namespace vgrasp {

class BackgroundModel {
 public:
  // Cells of side `cell` (m) holding a point of the empty-field frames within `ws`; the default
  // is the map resolution r = 3 mm (paper §2.4).
  BackgroundModel(const std::vector<Frame>& empty_field, const Workspace& ws, double cell = 0.003);
  // True when p lies in an occupied cell or one of its 26 neighbours (within 1-2 cells: 3-6 mm
  // with the default cell).
  bool near(const Eigen::Vector3f& p) const;
  size_t cells() const { return cells_.size(); }

 private:
  int64_t key(int x, int y, int z) const;
  double cell_;
  std::unordered_set<int64_t> cells_;
};

}  // namespace vgrasp
