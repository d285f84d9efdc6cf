#include "vgrasp/core/kinematics.h"

#include <cmath>

namespace vgrasp {

namespace {
double wrap(double a) { return std::remainder(a, 2.0 * M_PI); }
}  // namespace

bool ReachBound::may_reach(const Eigen::Isometry3d& T_world_hand) const {
  const Eigen::Vector3d v = T_world_hand * wrist_in_hand - axis_point;
  const double h = v.dot(axis), rho = (v - h * axis).norm();
  return std::hypot(rho - circle_radius, h - circle_height) <= max_distance;
}

std::optional<GraspIk> solve_grasp_ik(const Kinematics& k, const Eigen::Isometry3d& T_world_hand,
                                      const JointVector& current) {
  std::optional<GraspIk> best;
  Eigen::Isometry3d T = T_world_hand;
  const ReachBound* bound = k.reach_bound();
  for (int flip = 0; flip < 2; ++flip) {
    if (flip) T.linear() = T_world_hand.linear() * Eigen::Vector3d(1, -1, -1).asDiagonal();
    if (bound && !bound->may_reach(T)) continue;
    const auto q = k.inverse(T, current);
    if (q && (!best || joint_distance(*q, current) < joint_distance(best->q, current)))
      best = GraspIk{*q, T};
  }
  return best;
}

std::optional<std::vector<JointVector>> line_ik(const Kinematics& k,
                                                const Eigen::Isometry3d& T_start,
                                                const Eigen::Vector3d& shift, JointVector q,
                                                int steps, double max_jump) {
  std::vector<JointVector> out;
  auto step_pose = [&](int i) {
    Eigen::Isometry3d T = T_start;
    T.translation() += shift * (static_cast<double>(i) / steps);
    return T;
  };
  if (const ReachBound* bound = k.reach_bound())
    for (int i = 1; i <= steps; ++i)
      if (!bound->may_reach(step_pose(i))) return std::nullopt;
  for (int i = 1; i <= steps; ++i) {
    const Eigen::Isometry3d T = step_pose(i);
    const auto s = k.inverse(T, q);
    if (!s || joint_distance(*s, q) > max_jump) return std::nullopt;
    q = *s;
    out.push_back(q);
  }
  return out;
}

double directional_manipulability(const Jacobian& J, const Eigen::Vector3d& u) {
  const Eigen::Matrix<double, 3, 6> Jv = J.topRows<3>();
  const Eigen::Matrix3d A = Jv * Jv.transpose();
  Eigen::LDLT<Eigen::Matrix3d> ldlt(A);
  // A is positive semi-definite; near a singularity in u the quadratic form blows up.
  if (ldlt.info() != Eigen::Success || !ldlt.isPositive()) return 0.0;
  const double q = u.normalized().dot(ldlt.solve(u.normalized()));
  if (!std::isfinite(q) || q <= 0.0) return 0.0;
  return 1.0 / std::sqrt(q);
}

double joint_distance(const JointVector& a, const JointVector& b) {
  double s = 0;
  for (int i = 0; i < 6; ++i) s += std::abs(wrap(a[i] - b[i]));
  return s;
}

double arm_config_similarity(const JointVector& u, const JointVector& x) {
  return 1.0 - joint_distance(u, x) / M_PI;
}

}  // namespace vgrasp
