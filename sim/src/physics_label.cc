#include "vgrasp/sim/physics_label.h"

#include <mujoco/mujoco.h>

#include <cmath>

#include "finger_contacts.h"
#include "vgrasp/core/error.h"

namespace vgrasp::sim {

PhysicsLabel physics_label(World& world, const GraspCandidate& c, const GripperGeometry& g,
                           const PhysicsLabelParams& p) {
  const mjModel* m = world.model();
  mjData* d = world.data();
  const int hand = mj_name2id(m, mjOBJ_BODY, "kg2_hand");
  const int target = mj_name2id(m, mjOBJ_BODY, "hand_target");
  const int grip = mj_name2id(m, mjOBJ_ACTUATOR, "gripper");
  if (hand < 0 || target < 0 || grip < 0 || m->body_mocapid[target] < 0)
    throw Error(
        "physics label: the world has no free KG-2 (build it with WorldOptions::free_hand)");
  const int mocap = m->body_mocapid[target];
  const int hand_jnt = m->body_jntadr[hand];
  const int qadr = m->jnt_qposadr[hand_jnt], vadr = m->jnt_dofadr[hand_jnt];

  const Eigen::Isometry3d T_grasp = hand_base_pose(c.T_world_hand, g);
  const Eigen::Vector3d approach = c.T_world_hand.linear().col(0);
  Eigen::Isometry3d T_pre = T_grasp;
  T_pre.translation() -= p.pregrasp * approach;
  auto set_target = [&](const Eigen::Isometry3d& T) {
    const Eigen::Quaterniond q(T.linear());
    for (int k = 0; k < 3; ++k) d->mocap_pos[3 * mocap + k] = T.translation()[k];
    d->mocap_quat[4 * mocap + 0] = q.w();
    d->mocap_quat[4 * mocap + 1] = q.x();
    d->mocap_quat[4 * mocap + 2] = q.y();
    d->mocap_quat[4 * mocap + 3] = q.z();
  };
  // Start at the pre-grasp pose, fingers open, at rest.
  set_target(T_pre);
  {
    const Eigen::Quaterniond q(T_pre.linear());
    for (int k = 0; k < 3; ++k) d->qpos[qadr + k] = T_pre.translation()[k];
    d->qpos[qadr + 3] = q.w();
    d->qpos[qadr + 4] = q.x();
    d->qpos[qadr + 5] = q.y();
    d->qpos[qadr + 6] = q.z();
    for (int k = 0; k < 6; ++k) d->qvel[vadr + k] = 0;
  }
  d->ctrl[grip] = 0.0;
  mj_forward(m, d);
  const double dt = m->opt.timestep;
  auto run = [&](double seconds, auto&& each) {
    const int n = static_cast<int>(std::ceil(seconds / dt));
    for (int i = 0; i < n; ++i) {
      each(static_cast<double>(i + 1) / n);
      mj_step(m, d);
    }
  };
  auto touching = [&](int object_id) { return detail::touched_by_both_fingers(world, object_id); };
  std::vector<double> z0;
  for (const auto& o : world.objects()) z0.push_back(world.object_pose(o).translation().z());

  PhysicsLabel out;
  run(0.1, [&](double) {});  // let the weld catch the start pose
  run(p.approach_time, [&](double s) {
    Eigen::Isometry3d T = T_grasp;
    T.translation() = (1 - s) * T_pre.translation() + s * T_grasp.translation();
    set_target(T);
  });
  run(p.close_time, [&](double s) { d->ctrl[grip] = s * p.close_ctrl; });
  int held = 0;
  for (const auto& o : world.objects())
    if (touching(o.id)) held = o.id;
  if (held == 0) {
    out.outcome = "closed on nothing";
    return out;
  }
  Eigen::Isometry3d T_top = T_grasp;
  T_top.translation().z() += p.lift;
  run(p.lift_time, [&](double s) {
    Eigen::Isometry3d T = T_grasp;
    T.translation() = (1 - s) * T_grasp.translation() + s * T_top.translation();
    set_target(T);
  });
  run(p.hold_time, [&](double) {});
  const auto& obj = world.objects()[static_cast<size_t>(held - 1)];
  out.object = held;
  out.object_rise = world.object_pose(obj).translation().z() - z0[static_cast<size_t>(held - 1)];
  out.success = out.object_rise >= p.min_rise && touching(held);
  out.outcome = out.success ? "lifted" : "dropped";
  return out;
}

}  // namespace vgrasp::sim
