// Paper step V: removing unsafe candidates with the mapped v-cloud.
//  §3.1, Fig. 9 — key points: the palm key point must lie in the mapped v-cloud and at least 2r
//  from the object (the mapped cloud); both finger mid-length key points must lie in the v-cloud.
//  §3.2, Fig. 10, eq. 1 — grasp visibility: in the hand's closing plane, the area the fingers sweep
//  while closing (green) against the area the v-cloud covers (gray); V_g = N_intersection /
//  N_gripper, and candidates with V_g below the threshold (0.9) are removed.
#pragma once

#include <cstdint>
#include <vector>

#include "vgrasp/core/candidates.h"
#include "vgrasp/core/frame.h"
#include "vgrasp/core/gripper.h"
#include "vgrasp/core/occupancy_map.h"

namespace vgrasp {

struct VisibilityParams {
  double min_visibility = 0.9;  // paper §3.2: "a threshold (90% in our experiments)"
  int image_pixels = 60;        // paper §2.4: grasp images of 60 x 60 pixels, as GPD
  // image_pixels is the shipped classifier's input size, not a free parameter.
  //
  // Extension, off in the paper's method: the palm key point also counts as visible when a
  // camera's depth image sees past it (it projects into the image and lies at least sight_margin
  // in front of the measured depth). §3.1 removes a candidate whose palm point is not covered
  // because it is "out of the sensing area" or "the direct-sight of the camera is blocked"; the
  // v-cloud only reaches l = 7 cm from the surfaces, and the KG-2's palm sits 7.8 cm behind the
  // sampled point, so the v-cloud test also removes palms the cameras saw plainly
  // (bench/PERCEPTION.md, "The palm key point and the v-cloud's reach"). The 2r distance and the
  // finger key points are unchanged.
  bool palm_line_of_sight = false;
  // m; ~2.7 sigma of the D435's axial noise at 1 m (sim/depth_noise.h: z^2 * 0.08 / (f * B)).
  double sight_margin = 0.01;
  template <class S, class V>
  static void fields(S& s, V& v) {
    v.number("min_visibility", s.min_visibility, 0.0, 1.0, "V_g threshold, paper §3.2: 0.9");
    v.flag("palm_line_of_sight", s.palm_line_of_sight, "extension: the palm seen by a camera");
    v.number("sight_margin", s.sight_margin, 0.0, 0.1, "m, with palm_line_of_sight");
  }
};

// The images of Fig. 10 for one candidate, row = approach (x from palm 0 to fingertips), column =
// closing direction (y from -outer/2 to +outer/2); 1 = set.
struct GraspImages {
  int size = 0;
  std::vector<uint8_t> object;   // mapped cloud in the hand slab (Fig. 10 a)
  std::vector<uint8_t> gripper;  // swept by the closing fingers (Fig. 10 b, green)
  std::vector<uint8_t> vcloud;   // covered by the mapped v-cloud (Fig. 10 c, gray)
  int n_gripper = 0, n_intersection = 0;
  double visibility() const { return n_gripper ? double(n_intersection) / n_gripper : 0.0; }
};

struct KeyPoints {
  Eigen::Vector3d palm, finger1, finger2;  // world frame
};
KeyPoints key_points(const GraspCandidate& c, const GripperGeometry& g);

// Whether a camera saw past p_world: p projects inside some frame's image, in front of a valid
// depth by more than `margin` (the ray from that camera to p met nothing it measured).
bool seen_free(const std::vector<Frame>& frames, const Eigen::Vector3d& p_world, double margin);

enum class KeyPointVerdict : uint8_t { Pass, PalmNotVisible, PalmTooClose, FingerNotVisible };
// `sight`: the frames of VisibilityParams::palm_line_of_sight (nullptr: the paper's test, the palm
// in the v-cloud only).
KeyPointVerdict check_key_points(const GraspCandidate& c, const OccupancyMap& map,
                                 const GripperGeometry& g,
                                 const std::vector<Frame>* sight = nullptr,
                                 double sight_margin = 0.01);

GraspImages grasp_images(const GraspCandidate& c, const OccupancyMap& map, const GripperGeometry& g,
                         int pixels = 60);

struct FilterReport {
  int input = 0;
  int removed_palm_not_visible = 0, removed_palm_too_close = 0, removed_finger = 0;  // §3.1
  int removed_visibility = 0;                                                        // §3.2
  int output = 0;
  double seconds_keypoints = 0, seconds_visibility = 0;
};

// Applies §3.1 then §3.2; survivors keep their V_g in `visibility`. Order is preserved. `frames`
// (the map's) are needed only with p.palm_line_of_sight.
std::vector<GraspCandidate> filter_by_visibility(const std::vector<GraspCandidate>& in,
                                                 const OccupancyMap& map, const GripperGeometry& g,
                                                 const VisibilityParams& p,
                                                 FilterReport* report = nullptr, int threads = 2,
                                                 const std::vector<Frame>* frames = nullptr);

}  // namespace vgrasp
