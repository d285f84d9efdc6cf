// Synthetic depth images with known answers: an analytic ray caster for a ground plane z = 0 and
// axis-aligned boxes, seen by pinhole cameras looking at a target. Test helper only.
#pragma once

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <vector>

#include "vgrasp/core/frame.h"

namespace vgrasp::synthetic {

struct Box {
  Eigen::Vector3d min, max;
};

inline Eigen::Isometry3d look_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& target) {
  const Eigen::Vector3d z = (target - eye).normalized();
  Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ());
  if (x.norm() < 1e-9) x = Eigen::Vector3d::UnitX();
  x.normalize();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear().col(0) = x;
  T.linear().col(1) = z.cross(x);
  T.linear().col(2) = z;
  T.translation() = eye;
  return T;
}

// Distance t along o + t d to the nearest hit (plane or box), +inf if none.
inline double cast(const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                   const std::vector<Box>& boxes, bool plane) {
  double best = std::numeric_limits<double>::infinity();
  if (plane && d.z() < 0) best = -o.z() / d.z();
  for (const auto& b : boxes) {
    double t0 = 0, t1 = best;
    bool hit = true;
    for (int a = 0; a < 3 && hit; ++a) {
      if (std::fabs(d[a]) < 1e-15) {
        hit = o[a] >= b.min[a] && o[a] <= b.max[a];
        continue;
      }
      double ta = (b.min[a] - o[a]) / d[a], tb = (b.max[a] - o[a]) / d[a];
      if (ta > tb) std::swap(ta, tb);
      t0 = std::max(t0, ta);
      t1 = std::min(t1, tb);
      hit = t0 <= t1;
    }
    if (hit && t0 < best) best = t0;
  }
  return best;
}

inline Frame render(const Eigen::Isometry3d& T_world_cam, const std::vector<Box>& boxes,
                    bool plane = true, int W = 320, int H = 240, double f = 250.0) {
  Frame fr;
  fr.camera = "synthetic";
  fr.K = {W, H, f, f, W / 2.0 - 0.5, H / 2.0 - 0.5};
  fr.T_world_cam = T_world_cam;
  fr.depth.assign(static_cast<size_t>(W) * H, std::numeric_limits<float>::quiet_NaN());
  const Eigen::Vector3d o = T_world_cam.translation();
  for (int v = 0; v < H; ++v)
    for (int u = 0; u < W; ++u) {
      // Not normalised: the optical-axis component is 1, so t is the z-depth.
      const Eigen::Vector3d d =
          T_world_cam.linear() * Eigen::Vector3d((u - fr.K.cx) / f, (v - fr.K.cy) / f, 1.0);
      const double t = cast(o, d, boxes, plane);
      if (std::isfinite(t)) fr.depth[static_cast<size_t>(v) * W + u] = static_cast<float>(t);
    }
  return fr;
}

// The two cameras of the paper's rig (Fig. 13): azimuth ±60°, 0.6 m out, 0.6 m up, at O_f.
inline Eigen::Isometry3d rig_camera(int i) {
  const double az = (i == 0 ? 1 : -1) * M_PI / 3;
  return look_at({0.6 * std::cos(az), 0.6 * std::sin(az), 0.6}, {0, 0, 0});
}

}  // namespace vgrasp::synthetic
