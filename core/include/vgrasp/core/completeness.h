// Paper §4.4, eq. 3: the completeness of a point cloud, P = N_object / N_scene. The visible region
// is found by ray traversal: every camera ray is walked through a voxel grid over the field from
// the camera to its depth, and the voxels it crosses are visible. N_scene counts the visible voxels
// of the empty field (background only), N_object those with the objects in place, with the same
// cameras. P depends on the field and the cameras, not on any grasp method (§4.4).
#pragma once

#include <vector>

#include "vgrasp/core/cloud.h"
#include "vgrasp/core/frame.h"

namespace vgrasp {

struct CompletenessGrid {
  Workspace volume;      // the field's volume, world frame (e.g. field x, y and 0..0.2 m up)
  double voxel = 0.003;  // m
};

// Number of grid voxels that at least one ray of `frames` crosses before reaching its depth.
size_t visible_voxels(const std::vector<Frame>& frames, const CompletenessGrid& g);

struct Completeness {
  size_t n_object = 0, n_scene = 0;
  double p = 0.0;  // n_object / n_scene
};
// `with_objects` and `empty_field` must come from the same cameras (same poses and intrinsics).
Completeness completeness(const std::vector<Frame>& with_objects,
                          const std::vector<Frame>& empty_field, const CompletenessGrid& g);

}  // namespace vgrasp
