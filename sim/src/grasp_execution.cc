#include "vgrasp/sim/grasp_execution.h"

#include <mujoco/mujoco.h>

#include <cmath>

#include "finger_contacts.h"
#include "vgrasp/core/error.h"
#include "vgrasp/sim/arm_kinematics.h"
#include "vgrasp/sim/physics_label.h"

namespace vgrasp::sim {

const char* outcome_name(ExecutionOutcome o) {
  switch (o) {
    case ExecutionOutcome::Success:
      return "success";
    case ExecutionOutcome::PlanningFailure:
      return "planning failure";
    case ExecutionOutcome::CollidedOnApproach:
      return "collided on approach";
    case ExecutionOutcome::TouchedBeforeClosing:
      return "touched before closing";
    case ExecutionOutcome::ClosedOnNothing:
      return "closed on nothing";
    case ExecutionOutcome::DroppedWhileCarrying:
      return "dropped while carrying";
  }
  return "?";
}

bool object_in_box(const World& world, const PlacedObject& o) {
  const DropBox& b = world.config().box;
  const Eigen::Vector3d p = world.object_pose(o).translation() - b.center;
  return std::abs(p.x()) < 0.5 * b.inner.x() && std::abs(p.y()) < 0.5 * b.inner.y() &&
         p.z() > -0.01 && p.z() < b.inner.z();
}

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

// IK of the release pose: over the box, approach straight down, the yaw (of four) nearest `from`.
std::optional<JointVector> drop_ik(const Kinematics& kin, const World& world,
                                   const ExecutionParams& p, const JointVector& from) {
  std::optional<JointVector> q_drop;
  for (const Eigen::Isometry3d& T : release_poses(world, p.drop_height)) {
    const auto q = kin.inverse(T, from);
    if (q && (!q_drop || joint_distance(*q, from) < joint_distance(*q_drop, from))) q_drop = q;
  }
  return q_drop;
}

}  // namespace

bool drop_pose_reachable(const World& world, const GripperGeometry& g, const ExecutionParams& p) {
  const ArmKinematics kin(world, g);
  return drop_ik(kin, world, p, arm_joints(world)).has_value();
}

GraspPlan plan_grasp(const World& world, const Kinematics& kin,
                     const Eigen::Isometry3d& T_world_hand, const JointVector& q_start, int target,
                     uint64_t seed, const ExecutionParams& p) {
  GraspPlan plan;
  plan.q_start = q_start;
  auto fail = [&](const std::string& why) {
    plan.failure = why;
    return plan;
  };
  const auto grasp = solve_grasp_ik(kin, T_world_hand, q_start);
  if (!grasp) return fail("no IK for the grasp pose");
  plan.T_grasp = grasp->T_world_hand;
  plan.q_grasp = grasp->q;
  const Eigen::Vector3d approach = plan.T_grasp.linear().col(0);
  // The approach line is solved backwards from the grasp (as the detector checks it), then run
  // forwards: pre-grasp -> grasp.
  const auto back = line_ik(kin, plan.T_grasp, -p.pregrasp * approach, grasp->q);
  if (!back) return fail("no IK along the approach");
  plan.approach.assign(back->rbegin(), back->rend());
  plan.approach.push_back(grasp->q);
  const auto lift = line_ik(kin, plan.T_grasp, Eigen::Vector3d(0, 0, p.lift), grasp->q);
  if (!lift) return fail("no IK along the lift");
  plan.lift.push_back(grasp->q);
  plan.lift.insert(plan.lift.end(), lift->begin(), lift->end());
  const std::optional<JointVector> q_drop = drop_ik(kin, world, p, plan.lift.back());
  if (!q_drop) return fail("no IK over the box");
  plan.q_drop = *q_drop;
  const JointVector lo = kin.lower(), hi = kin.upper();
  const ArmCollisionChecker checker(world);
  const auto to_pre =
      plan_joint_path(checker, q_start, plan.approach.front(), lo, hi, seed, p.planner);
  if (!to_pre) return fail("no collision-free path to the pre-grasp pose");
  plan.to_pre = *to_pre;
  // The carry path is checked against the scene as it is now, with the target (which will be in
  // the hand) ignored.
  const auto to_box = [&]() -> std::optional<JointPath> {
    if (!checker.segment_in_collision(plan.lift.back(), *q_drop, target))
      return JointPath{{plan.lift.back(), *q_drop}, false};
    return plan_joint_path(checker, plan.lift.back(), *q_drop, lo, hi, seed + 1, p.planner);
  }();
  if (!to_box) return fail("no collision-free path to the box");
  plan.to_box = *to_box;
  const auto to_park = plan_joint_path(checker, *q_drop, q_start, lo, hi, seed + 2, p.planner);
  if (!to_park) return fail("no collision-free path back to the park pose");
  plan.to_park = *to_park;
  return plan;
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
    r.outcome = ExecutionOutcome::PlanningFailure;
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
  const double approach_seg = -(p.pregrasp / 8) / p.approach_speed;
  const double lift_seg = -(p.lift / 8) / p.approach_speed;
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
    lifted = rise > 0.5 * p.lift && detail::touched_by_both_fingers(world, r.held);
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
    r.outcome = ExecutionOutcome::Success;
  } else if (collided) {
    r.outcome = ExecutionOutcome::CollidedOnApproach;
    r.detail = "pressed into " + collided_with;
  } else if (pushed) {
    r.outcome = ExecutionOutcome::TouchedBeforeClosing;
  } else if (!held) {
    r.outcome = ExecutionOutcome::ClosedOnNothing;
  } else {
    r.outcome = ExecutionOutcome::DroppedWhileCarrying;
    r.detail = !lifted    ? "not lifted with the hand"
               : !carried ? "fell out while carried"
                          : "released but missed the box";
  }
  return r;
}

}  // namespace vgrasp::sim
