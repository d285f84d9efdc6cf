#include "vgrasp/sim/physics_label.h"

#include <mujoco/mujoco.h>

#include <cmath>

#include "finger_contacts.h"
#include "vgrasp/core/error.h"
#include "vgrasp/world_model/grasp_plan.h"

namespace vgrasp::sim {

using namespace world_model;

int grasp_target(const World& world, const Eigen::Isometry3d& T_world_hand,
                 const GripperGeometry& g) {
  const Eigen::Vector3d centre =
      T_world_hand.translation() + 0.5 * g.depth * T_world_hand.linear().col(0);
  double best = 0.08;  // an object centre farther than this from the grasp centre is no target
  int target = 0;
  for (const auto& o : world.objects()) {
    const double dist = (world.object_pose(o).translation() - centre).norm();
    if (dist < best) {
      best = dist;
      target = o.id;
    }
  }
  return target;
}

void set_free_hand_pose(World& world, const Eigen::Isometry3d& T) {
  const mjModel* m = world.model();
  mjData* d = world.data();
  const int hand = mj_name2id(m, mjOBJ_BODY, "kg2_hand");
  if (hand < 0 || m->body_jntadr[hand] < 0)
    throw Error(
        "physics label: the world has no free KG-2 (build it with WorldOptions::free_hand)");
  const int qadr = m->jnt_qposadr[m->body_jntadr[hand]], vadr = m->jnt_dofadr[m->body_jntadr[hand]];
  const Eigen::Quaterniond q(T.linear());
  for (int k = 0; k < 3; ++k) d->qpos[qadr + k] = T.translation()[k];
  d->qpos[qadr + 3] = q.w();
  d->qpos[qadr + 4] = q.x();
  d->qpos[qadr + 5] = q.y();
  d->qpos[qadr + 6] = q.z();
  for (int k = 0; k < 6; ++k) d->qvel[vadr + k] = 0;
}

namespace {

// The release pose whose yaw, of four, turns the hand least from T_from: what drop_ik picks for
// the arm, in the hand frame.
Eigen::Isometry3d release_pose(const World& world, const Eigen::Isometry3d& T_from,
                               double drop_height) {
  Eigen::Isometry3d best = Eigen::Isometry3d::Identity();
  double best_angle = 1e9;
  for (const Eigen::Isometry3d& T : release_poses(world, drop_height)) {
    const double angle = Eigen::AngleAxisd(T_from.linear().transpose() * T.linear()).angle();
    if (angle < best_angle) {
      best_angle = angle;
      best = T;
    }
  }
  return best;
}

}  // namespace

PhysicsLabel physics_label(World& world, const GraspCandidate& c, const GripperGeometry& g,
                           const PhysicsLabelParams& p) {
  const mjModel* m = world.model();
  mjData* d = world.data();
  const int hand = mj_name2id(m, mjOBJ_BODY, "kg2_hand");
  const int target_body = mj_name2id(m, mjOBJ_BODY, "hand_target");
  const int grip = mj_name2id(m, mjOBJ_ACTUATOR, "gripper");
  if (hand < 0 || target_body < 0 || grip < 0 || m->body_mocapid[target_body] < 0)
    throw Error(
        "physics label: the world has no free KG-2 (build it with WorldOptions::free_hand)");
  const int mocap = m->body_mocapid[target_body];

  PhysicsLabel out;
  out.target = grasp_target(world, c.T_world_hand, g);
  if (out.target == 0 && p.aimed_only) {
    out.outcome = "no target";
    return out;
  }

  const Eigen::Isometry3d T_grasp = hand_base_pose(c.T_world_hand, g);
  const Eigen::Vector3d approach = c.T_world_hand.linear().col(0);
  Eigen::Isometry3d T_pre = T_grasp;
  T_pre.translation() -= p.motion.pregrasp * approach;
  auto set_target = [&](const Eigen::Isometry3d& T) {
    const Eigen::Quaterniond q(T.linear());
    for (int k = 0; k < 3; ++k) d->mocap_pos[3 * mocap + k] = T.translation()[k];
    d->mocap_quat[4 * mocap + 0] = q.w();
    d->mocap_quat[4 * mocap + 1] = q.x();
    d->mocap_quat[4 * mocap + 2] = q.y();
    d->mocap_quat[4 * mocap + 3] = q.z();
  };
  // The pre-shape (hand_frame.h): fingers placed at it, at rest, and held there by the actuator.
  d->ctrl[grip] = p.open_ctrl;
  for (const char* name : {"finger_1", "finger_2", "finger_tip_1", "finger_tip_2"}) {
    const int j = mj_name2id(m, mjOBJ_JOINT, name);
    if (j < 0) throw Error(std::string("physics label: the free KG-2 has no joint ") + name);
    const bool tip = std::string(name).find("tip") != std::string::npos;
    d->qpos[m->jnt_qposadr[j]] = tip ? 0.0 : p.open_ctrl;  // tips unbent
    d->qvel[m->jnt_dofadr[j]] = 0.0;
  }

  // Step 2: the approach swept kinematically with the fingers as they are (open), against
  // everything but the target.
  if (p.sweep_poses > 0) {
    std::vector<char> own(static_cast<size_t>(m->ngeom), 0);
    for (int gi = 0; gi < m->ngeom; ++gi)
      for (int b = m->geom_bodyid[gi]; b > 0; b = m->body_parentid[b])
        if (b == hand) own[static_cast<size_t>(gi)] = 1;
    for (int k = 0; k < p.sweep_poses; ++k) {
      const double s = p.sweep_poses == 1 ? 1.0 : static_cast<double>(k) / (p.sweep_poses - 1);
      Eigen::Isometry3d T = T_grasp;
      T.translation() = (1 - s) * T_pre.translation() + s * T_grasp.translation();
      set_free_hand_pose(world, T);
      mj_fwdPosition(m, d);
      for (int i = 0; i < d->ncon; ++i) {
        const mjContact& con = d->contact[i];
        const bool a = own[static_cast<size_t>(con.geom1)], b = own[static_cast<size_t>(con.geom2)];
        if (a == b || con.dist > -p.penetration) continue;
        const int other = a ? con.geom2 : con.geom1;
        if (out.target && world.object_of_geom(other) == out.target) continue;
        out.outcome = "collided on approach";
        const char* name = mj_id2name(m, mjOBJ_GEOM, other);
        const char* mine = mj_id2name(m, mjOBJ_GEOM, a ? con.geom1 : con.geom2);
        out.detail = std::string(mine ? mine : "hand") + " pressed into " +
                     (name ? name : "geom " + std::to_string(other)) + " at " +
                     std::to_string((1 - s) * p.motion.pregrasp) + " m before the grasp pose";
        return out;
      }
    }
  }

  // Start at the pre-grasp pose, fingers open, at rest.
  set_target(T_pre);
  set_free_hand_pose(world, T_pre);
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
  std::vector<Eigen::Vector3d> start;
  for (const auto& o : world.objects()) start.push_back(world.object_pose(o).translation());
  auto object_at = [&](int id) -> const PlacedObject& {
    return world.objects()[static_cast<size_t>(id - 1)];
  };

  run(0.1, [&](double) {});  // let the weld catch the start pose
  run(p.approach_time, [&](double s) {
    Eigen::Isometry3d T = T_grasp;
    T.translation() = (1 - s) * T_pre.translation() + s * T_grasp.translation();
    set_target(T);
  });
  // Step 3: the execution fails an attempt whose target moved before the fingers closed.
  if (out.target && p.push_tolerance > 0 &&
      (world.object_pose(object_at(out.target)).translation() -
       start[static_cast<size_t>(out.target - 1)])
              .norm() > p.push_tolerance) {
    out.outcome = "touched before closing";
    return out;
  }
  run(p.close_time, [&](double s) { d->ctrl[grip] = s * p.close_ctrl; });
  int held = 0;
  if (p.aimed_only) {
    if (touching(out.target)) held = out.target;
  } else {
    for (const auto& o : world.objects())
      if (touching(o.id)) held = o.id;
  }
  if (held == 0) {
    bool other = false;
    for (const auto& o : world.objects()) other = other || touching(o.id);
    out.outcome = other ? "closed on another object" : "closed on nothing";
    return out;
  }
  Eigen::Isometry3d T_top = T_grasp;
  T_top.translation().z() += p.motion.lift;
  run(p.lift_time, [&](double s) {
    Eigen::Isometry3d T = T_grasp;
    T.translation() = (1 - s) * T_grasp.translation() + s * T_top.translation();
    set_target(T);
  });
  run(p.hold_time, [&](double) {});
  // Lifted: the target rose with the hand and is still between the fingers (judged here, before
  // the carry takes it down to the box).
  out.object = held;
  out.object_rise = world.object_pose(object_at(held)).translation().z() -
                    start[static_cast<size_t>(held - 1)].z();
  const bool lifted = out.object_rise >= p.min_rise && touching(held);
  if (lifted && p.carry) {
    // Step 4: to the release pose as the arm's planned transit goes — clear of the field and the
    // box walls (plan_grasp checks that path against the scene): up to a safe height while
    // turning, across, then down; each leg on a cubic profile (the arm accelerates and brakes the
    // same way), then held before the fingers would open.
    const Eigen::Isometry3d T_rel_hand = release_pose(
        world, T_top * T_link6_hand(g), p.drop_height);  // T_top is the base; hand frame here
    const Eigen::Isometry3d T_rel = hand_base_pose(T_rel_hand, g);
    const double z_safe =
        std::max(T_top.translation().z(), T_rel.translation().z()) + p.carry_clearance;
    const Eigen::Quaterniond q0(T_top.linear()), q1(T_rel.linear());
    const Eigen::Vector3d a0 = T_top.translation(), a1(a0.x(), a0.y(), z_safe),
                          a2(T_rel.translation().x(), T_rel.translation().y(), z_safe),
                          a3 = T_rel.translation();
    auto leg = [&](double share, const Eigen::Vector3d& from, const Eigen::Vector3d& to,
                   double turn0, double turn1) {
      run(share * p.carry_time, [&](double s) {
        const double h = s * s * (3 - 2 * s);
        Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
        T.linear() = q0.slerp(turn0 + h * (turn1 - turn0), q1).toRotationMatrix();
        T.translation() = (1 - h) * from + h * to;
        set_target(T);
      });
    };
    leg(0.3, a0, a1, 0.0, 0.5);
    leg(0.5, a1, a2, 0.5, 1.0);
    leg(0.2, a2, a3, 1.0, 1.0);
    run(p.hold_time, [&](double) {});
  }
  // Carried: over the box, still between both fingers (opening there drops it in).
  out.success = lifted && touching(held);
  out.outcome = out.success ? "lifted" : lifted ? "dropped while carried" : "dropped";
  return out;
}

}  // namespace vgrasp::sim
