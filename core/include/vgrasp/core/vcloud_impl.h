// Inline part of vcloud.h (the per-point loop, kept in the header so the visitor inlines).
#pragma once

#include <cmath>

namespace vgrasp {

inline Eigen::Matrix3f point_frame(const Eigen::Vector3f& p_cam) {
  const Eigen::Vector3f z = p_cam.normalized();
  Eigen::Vector3f x = Eigen::Vector3f::UnitX() - z.x() * z;  // camera x with its ray part removed
  x.normalize();
  Eigen::Matrix3f R;
  R.col(0) = x;
  R.col(1) = z.cross(x);
  R.col(2) = z;
  return R;
}

template <typename Visit>
void for_each_typed_point_in_rows(const Frame& f, const std::vector<PointType>& types,
                                  const Workspace& ws, int v0, int v1, Visit&& visit) {
  const auto& K = f.K;
  const Eigen::Matrix3f R_wc = f.T_world_cam.linear().cast<float>();
  const Eigen::Vector3f t_wc = f.T_world_cam.translation().cast<float>();
  for (int v = v0; v < v1; ++v)
    for (int u = 0; u < K.width; ++u) {
      const size_t i = static_cast<size_t>(v) * K.width + u;
      const PointType t = types[i];
      // Noise points (Table 1) are isolated flying pixels: neither cloud nor v-cloud.
      if (t == PointType::Invalid || t == PointType::Noise) continue;
      const float z = f.depth[i];
      const Eigen::Vector3f pc(static_cast<float>((u - K.cx) / K.fx) * z,
                               static_cast<float>((v - K.cy) / K.fy) * z, z);
      const Eigen::Vector3f pw = R_wc * pc + t_wc;
      if (ws.contains(pw)) visit(pw, pc, t, R_wc);
    }
}

template <typename Visit>
void for_each_typed_point(const Frame& f, const std::vector<PointType>& types, const Workspace& ws,
                          Visit&& visit) {
  for_each_typed_point_in_rows(f, types, ws, 0, f.K.height, visit);
}

template <typename Visit>
void for_each_vcloud_point_in_rows(const Frame& f, const std::vector<PointType>& types,
                                   const Patterns& pats, const Workspace& ws, int v0, int v1,
                                   Visit&& visit) {
  for_each_typed_point_in_rows(f, types, ws, v0, v1,
                               [&](const Eigen::Vector3f& pw, const Eigen::Vector3f& pc,
                                   PointType t, const Eigen::Matrix3f& R_wc) {
                                 const Eigen::Matrix3f R =
                                     R_wc * point_frame(pc);  // Σ_i in the world
                                 if (t == PointType::Surface) {
                                   // The short line along the ray: R * (0, 0, z) is R.col(2) * z
                                   // exactly (the other two products are zeros), three
                                   // multiplications instead of nine.
                                   const Eigen::Vector3f axis = R.col(2);
                                   for (const auto& q : pats[t])
                                     visit(Eigen::Vector3f(pw + axis * q.z()));
                                   return;
                                 }
                                 for (const auto& q : pats[t]) visit(Eigen::Vector3f(pw + R * q));
                               });
}

template <typename Visit>
void for_each_vcloud_point(const Frame& f, const std::vector<PointType>& types,
                           const Patterns& pats, const Workspace& ws, Visit&& visit) {
  for_each_vcloud_point_in_rows(f, types, pats, ws, 0, f.K.height, visit);
}

}  // namespace vgrasp
