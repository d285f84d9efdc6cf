// Paper §2.3–2.4, Figs. 5–7: the visible point cloud (v-cloud), the "visible region of interest"
// between the objects and the camera. Each typed point (point_types.h) places its pattern in its
// own frame Σ_i (origin on the point, Z_i along the camera ray, away from the camera; X_i and Y_i
// follow the image's right and down). Patterns come from three basic shapes at resolution r and
// thickness l — a short line, a circle (disk) and a sphere (ball) — cut to the open directions of
// the point's type. No pattern point lies on the origin or on the +Z_i half-axis behind the point:
// both are outside the visible region.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

#include "vgrasp/core/cloud.h"
#include "vgrasp/core/frame.h"
#include "vgrasp/core/gripper.h"
#include "vgrasp/core/point_types.h"

namespace vgrasp {

struct VCloudParams {
  // paper §2.4: "r ≈ 3 mm" — one v-cloud point per grasp-image pixel.
  double r = 0.003;
  // paper §2.4: "l turned out to be (√2 × 0.12)/2 ≈ 0.07 m". That arithmetic gives 0.085 m, not
  // 0.07 m; derive_thickness() implements the rule, and the experiments' 0.07 m stays the default.
  double l = 0.07;
  // paper §2.5: d "slightly bigger than the thickness of the v-cloud (l)".
  double d = kDefaultDepthThreshold;
  // Throws vgrasp::Error unless 0.5 mm <= r <= 2 cm, r < l <= 0.3 m and d > 0.
  void validate() const;
};

// §2.4's rule for l: the radius of a sphere covering the whole (open) gripper.
double derive_thickness(const GripperGeometry& g);
// §2.4's rule for r: the grasp image's pixel size, so each pixel receives one v-cloud point.
// `image_extent` is the length the grasp image spans (m), `pixels` its side (60 in GPD and §2.4).
double derive_resolution(double image_extent, int pixels);

// The 15 patterns of Fig. 7 (index = PointType value; Noise and Invalid have none), in Σ_i.
struct Patterns {
  std::array<std::vector<Eigen::Vector3f>, 16> of;
  const std::vector<Eigen::Vector3f>& operator[](PointType t) const {
    return of[static_cast<int>(t)];
  }
};
Patterns make_patterns(double r, double l);

// The frame Σ_i of a point p (camera optical frame): Z along the ray, X and Y closest to the
// camera's x and y. Columns X, Y, Z.
Eigen::Matrix3f point_frame(const Eigen::Vector3f& p_cam);

// Visits every typed point of one frame (not Invalid, not Noise) inside `ws`:
// visit(p_world, p_cam, type, R_world_cam).
template <typename Visit>
void for_each_typed_point(const Frame& f, const std::vector<PointType>& types, const Workspace& ws,
                          Visit&& visit);

// Visits every v-cloud point of one frame in the world frame. Only pixels whose back-projection
// lies inside `ws` contribute (the crop of step I). `visit(const Eigen::Vector3f&)` is called once
// per pattern point; points may repeat (the map deduplicates them).
template <typename Visit>
void for_each_vcloud_point(const Frame& f, const std::vector<PointType>& types,
                           const Patterns& pats, const Workspace& ws, Visit&& visit);

}  // namespace vgrasp

#include "vgrasp/core/vcloud_impl.h"
