#include "vgrasp/sim/grasp_execution.h"

#include <mujoco/mujoco.h>

#include <cmath>

#include "finger_contacts.h"
#include "vgrasp/core/error.h"
#include "vgrasp/core/param_fields.h"
#include "vgrasp/sim/physics_label.h"
#include "vgrasp/world_model/arm_kinematics.h"

namespace vgrasp::sim {

using namespace world_model;

namespace {

// Joint-space position control through the arm's own servos: the command is the desired angle,
// offset by the gravity/Coriolis torque the servo must supply (the Kinova controller's gravity
// compensation) and by the velocity term of the servo's damping, so the arm tracks without lag.
class ArmDriver {
 public:
  ArmDriver(World& w) : w_(w), m_(w.model()), d_(w.data()), a_(arm_addresses(w)) {
    for (int j = 0; j < 6; ++j) {
      kp_[j] = m_->actuator_gainprm[a_.actuator[j] * mjNGAIN];
      kd_[j] = -m_->actuator_biasprm[a_.actuator[j] * mjNBIAS + 2];
    }
  }
  JointVector q() const {
    JointVector q;
    for (int j = 0; j < 6; ++j) q[j] = d_->qpos[a_.qpos[j]];
    return q;
  }
  void set_gripper(double c) { d_->ctrl[a_.gripper_actuator] = c; }
  double gripper() const { return d_->ctrl[a_.gripper_actuator]; }
  // One physics step toward q_des moving at qd_des; `monitor` runs after the step.
  template <class F>
  void step(const JointVector& q_des, const JointVector& qd_des, F&& monitor) {
    for (int j = 0; j < 6; ++j) {
      const double tau = d_->qfrc_bias[a_.dof[j]];
      d_->ctrl[a_.actuator[j]] = q_des[j] + (tau + kd_[j] * qd_des[j]) / kp_[j];
    }
    mj_step(m_, d_);
    time_ += m_->opt.timestep;
    monitor();
  }
  // Follows the waypoints, each segment a smooth (cubic) blend timed by `speed` (rad/s for the
  // fastest joint), then holds the last one for `hold` s.
  template <class F>
  // speed <= 0: every segment takes -speed seconds (Cartesian moves of known length).
  void follow(const std::vector<JointVector>& wps, double speed, double hold, F&& monitor,
              double min_segment = 0.15) {
    const double dt = m_->opt.timestep;
    for (size_t i = 1; i < wps.size(); ++i) {
      const JointVector a = wps[i - 1], b = wps[i];
      const double T =
          speed <= 0 ? -speed : std::max(min_segment, 1.5 * (b - a).cwiseAbs().maxCoeff() / speed);
      const int n = std::max(1, static_cast<int>(std::ceil(T / dt)));
      for (int k = 1; k <= n; ++k) {
        const double s = static_cast<double>(k) / n;
        const double h = s * s * (3 - 2 * s), dh = 6 * s * (1 - s) / T;
        step(a + h * (b - a), dh * (b - a), monitor);
      }
    }
    const int n = static_cast<int>(std::ceil(hold / dt));
    for (int k = 0; k < n; ++k) step(wps.back(), JointVector::Zero(), monitor);
  }
  template <class F>
  void gripper_to(double target, double seconds, const JointVector& q_hold, F&& monitor) {
    const double dt = m_->opt.timestep, from = gripper();
    const int n = std::max(1, static_cast<int>(std::ceil(seconds / dt)));
    for (int k = 1; k <= n; ++k) {
      set_gripper(from + (target - from) * std::min(1.0, 1.5 * k / n));
      step(q_hold, JointVector::Zero(), monitor);
    }
  }
  double time() const { return time_; }
  const ArmAddresses& addresses() const { return a_; }

 private:
  World& w_;
  const mjModel* m_;
  mjData* d_;
  ArmAddresses a_;
  double kp_[6], kd_[6];
  double time_ = 0;
};

Eigen::Isometry3d body_pose(const World& w, int body) {
  const mjData* d = w.data();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() =
      Eigen::Vector3d(d->xpos[3 * body], d->xpos[3 * body + 1], d->xpos[3 * body + 2]);
  T.linear() = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->xmat + 9 * body);
  return T;
}

}  // namespace

void ExecutionParams::validate() const {
  check_fields(*this, "execution");
  motion.validate();
}

ExecutionResult execute_grasp(World& world, const Eigen::Isometry3d& T_world_hand,
                              const GripperGeometry& g, uint64_t seed, const ExecutionParams& p) {
  ExecutionResult r;
  const ArmKinematics kin(world, g);
  const JointVector q_park = arm_joints(world);
  r.target = grasp_target(world, T_world_hand, g);
  // --- Plan everything before the arm moves.
  const GraspPlan plan = plan_grasp(world, kin, T_world_hand, q_park, r.target, seed, p);
  if (!plan.failure.empty()) {
    r.outcome = bench::Outcome::PlanningFailure;
    r.detail = plan.failure;
    return r;
  }
  const JointVector lo = kin.lower(), hi = kin.upper();
  const JointPath* to_pre = &plan.to_pre;
  const JointPath* to_box = &plan.to_box;
  const JointPath* to_park = &plan.to_park;
  const std::optional<JointVector> q_drop = plan.q_drop;
  r.used_planner = to_pre->planned || to_box->planned || to_park->planned;

  // --- Execute through the physics.
  ArmDriver arm(world);
  const mjModel* m = world.model();
  const mjData* d = world.data();
  const int base = mj_name2id(m, mjOBJ_BODY, "mico2_base");
  std::vector<char> robot(m->ngeom, 0);
  for (int gi = 0; gi < m->ngeom; ++gi)
    for (int b = m->geom_bodyid[gi]; b > 0; b = m->body_parentid[b])
      if (b == base) robot[gi] = 1;
  bool collided = false;
  std::string collided_with;
  // Collisions count from the park pose until the fingers start closing: the arm or hand pressing
  // into anything but the target.
  auto watch_collisions = [&] {
    if (collided) return;
    for (int i = 0; i < d->ncon; ++i) {
      const mjContact& c = d->contact[i];
      if (robot[c.geom1] == robot[c.geom2] || c.dist > -p.penetration) continue;
      const int other = robot[c.geom1] ? c.geom2 : c.geom1;
      if (r.target && world.object_of_geom(other) == r.target) continue;
      collided = true;
      const char* n = mj_id2name(m, mjOBJ_GEOM, other);
      collided_with = n ? n : "geom " + std::to_string(other);
      return;
    }
  };
  auto none = [] {};
  const PlacedObject* target =
      r.target ? &world.objects()[static_cast<size_t>(r.target - 1)] : nullptr;
  const Eigen::Vector3d target_start =
      target ? Eigen::Vector3d(world.object_pose(*target).translation()) : Eigen::Vector3d::Zero();

  arm.set_gripper(p.open_ctrl);
  arm.follow(to_pre->waypoints, p.joint_speed, 0.2, watch_collisions);
  const std::vector<JointVector>& in = plan.approach;
  // Cartesian moves in 8 segments of known length: timed by the approach speed.
  const double approach_seg = -(p.motion.pregrasp / 8) / p.approach_speed;
  const double lift_seg = -(p.motion.lift / 8) / p.approach_speed;
  arm.follow(in, approach_seg, 0.2, watch_collisions);
  const bool pushed =
      target && (world.object_pose(*target).translation() - target_start).norm() > p.push_tolerance;
  arm.gripper_to(p.close_ctrl, p.close_time, in.back(), none);
  r.held = detail::held_object(world);
  Eigen::Isometry3d T_hand_obj0 = Eigen::Isometry3d::Identity();
  const PlacedObject* held = r.held ? &world.objects()[static_cast<size_t>(r.held - 1)] : nullptr;
  bool lifted = false, carried = false;
  const double held_z0 = held ? world.object_pose(*held).translation().z() : 0.0;
  if (held)
    T_hand_obj0 = body_pose(world, arm.addresses().link6_body).inverse() * world.object_pose(*held);
  if (held) {
    arm.follow(plan.lift, lift_seg, 0.1, none);
    const double rise = world.object_pose(*held).translation().z() - held_z0;
    lifted = rise > 0.5 * p.motion.lift && detail::touched_by_both_fingers(world, r.held);
    arm.follow(to_box->waypoints, p.joint_speed, 0.3, none);
    carried = detail::touched_by_both_fingers(world, r.held);
    const Eigen::Isometry3d T_hand_obj1 =
        body_pose(world, arm.addresses().link6_body).inverse() * world.object_pose(*held);
    r.slip = (T_hand_obj1.translation() - T_hand_obj0.translation()).norm();
  }
  arm.gripper_to(0.0, p.open_time, held ? *q_drop : in.back(), none);
  if (p.kinematic_return) {
    if (held) {
      // Wait at the drop pose until the released object rests (in the box, on its rim or on the
      // floor), at least settle_time.
      const int n_rest = std::max(1, static_cast<int>(std::ceil(p.rest_time / m->opt.timestep)));
      const int n_min = static_cast<int>(std::ceil(p.settle_time / m->opt.timestep));
      const int n_max = static_cast<int>(std::ceil(p.max_rest_wait / m->opt.timestep));
      int calm = 0;
      for (int k = 0; k < n_max && !(k >= n_min && calm >= n_rest); ++k) {
        arm.step(*q_drop, JointVector::Zero(), none);
        const mjtNum* v = d->qvel + held->qvel_adr;
        const double lin = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]),
                     ang = std::sqrt(v[3] * v[3] + v[4] * v[4] + v[5] * v[5]);
        calm = lin < p.rest_speed && ang < 10 * p.rest_speed ? calm + 1 : 0;
      }
    } else {
      // Back out along the approach (the fingers may still drag something), then home.
      std::vector<JointVector> out(in.rbegin(), in.rend());
      arm.follow(out, approach_seg, 0.0, none);
    }
    set_arm_joints(world, q_park);
  } else if (held) {
    arm.follow(to_park->waypoints, p.joint_speed, p.settle_time, none);
  } else {
    // Back out along the approach, then home.
    std::vector<JointVector> out(in.rbegin(), in.rend());
    arm.follow(out, approach_seg, 0.0, none);
    const auto home =
        plan_joint_path(ArmCollisionChecker(world), arm.q(), q_park, lo, hi, seed + 3, p.planner);
    arm.follow(home ? home->waypoints : std::vector<JointVector>{arm.q(), q_park}, p.joint_speed,
               p.settle_time, none);
  }
  r.sim_time = arm.time();

  if (held && object_in_box(world, *held)) {
    r.outcome = bench::Outcome::Success;
  } else if (collided) {
    r.outcome = bench::Outcome::CollidedOnApproach;
    r.detail = "pressed into " + collided_with;
  } else if (pushed) {
    r.outcome = bench::Outcome::TouchedBeforeClosing;
  } else if (!held) {
    r.outcome = bench::Outcome::ClosedOnNothing;
  } else {
    r.outcome = bench::Outcome::DroppedWhileCarrying;
    r.detail = !lifted    ? "not lifted with the hand"
               : !carried ? "fell out while carried"
                          : "released but missed the box";
  }
  return r;
}

}  // namespace vgrasp::sim
