// Formatting helpers for composing MJCF text. Private to world_model/.
#pragma once

#include <Eigen/Geometry>
#include <cstdio>
#include <string>

namespace vgrasp::world_model::mjcf {

inline std::string num(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.9g", x);
  return b;
}
inline std::string vec(const Eigen::Vector3d& v) {
  return num(v.x()) + " " + num(v.y()) + " " + num(v.z());
}
inline std::string quat(const Eigen::Quaterniond& q) {
  return num(q.w()) + " " + num(q.x()) + " " + num(q.y()) + " " + num(q.z());
}
inline std::string pose_attrs(const Eigen::Isometry3d& T) {
  return "pos=\"" + vec(T.translation()) + "\" quat=\"" + quat(Eigen::Quaterniond(T.linear())) +
         "\"";
}

}  // namespace vgrasp::world_model::mjcf
