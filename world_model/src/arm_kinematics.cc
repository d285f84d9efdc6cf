#include "vgrasp/world_model/arm_kinematics.h"

#include "query_model.h"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "vgrasp/base/error.h"
#include "vgrasp/base/random.h"
#include "vgrasp/world_model/hand_frame.h"

namespace vgrasp::world_model {

ArmAddresses arm_addresses(const SceneModel& world) {
  const mjModel* m = world.model();
  ArmAddresses a{};
  for (int j = 0; j < 6; ++j) {
    const std::string n = "joint_" + std::to_string(j + 1);
    const int jid = mj_name2id(m, mjOBJ_JOINT, n.c_str());
    const int aid = mj_name2id(m, mjOBJ_ACTUATOR, n.c_str());
    if (jid < 0 || aid < 0)
      throw Error("arm: the world has no Mico2 joint or actuator '" + n + "' (free-hand world?)");
    a.qpos[j] = m->jnt_qposadr[jid];
    a.dof[j] = m->jnt_dofadr[jid];
    a.actuator[j] = aid;
  }
  a.gripper_actuator = mj_name2id(m, mjOBJ_ACTUATOR, "gripper");
  a.link6_body = mj_name2id(m, mjOBJ_BODY, "link_6");
  if (a.gripper_actuator < 0 || a.link6_body < 0) throw Error("arm: no gripper actuator or link_6");
  return a;
}

JointVector arm_joints(const SceneModel& world) {
  const ArmAddresses a = arm_addresses(world);
  JointVector q;
  for (int j = 0; j < 6; ++j) q[j] = world.data()->qpos[a.qpos[j]];
  return q;
}

void set_arm_joints(SceneModel& world, const JointVector& q) {
  const ArmAddresses a = arm_addresses(world);
  mjData* d = world.data();
  for (int j = 0; j < 6; ++j) {
    d->qpos[a.qpos[j]] = q[j];
    d->qvel[a.dof[j]] = 0;
  }
  mj_forward(world.model(), d);
}

Eigen::Isometry3d end_effector_in_hand(const SceneModel& world, const GripperGeometry& g) {
  const mjModel* m = world.model();
  const int site = mj_name2id(m, mjOBJ_SITE, "end_effector");
  const int link6 = arm_addresses(world).link6_body;
  if (site < 0) throw Error("robot model: no site 'end_effector'");
  // Both poses relative to link_6 from the model's body/site offsets (no state needed).
  mjData* d = mj_makeData(m);
  mj_forward(m, d);
  auto pose = [&](const double* pos, const double* mat) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation() = Eigen::Vector3d(pos[0], pos[1], pos[2]);
    T.linear() = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(mat);
    return T;
  };
  const Eigen::Isometry3d T_world_link6 = pose(d->xpos + 3 * link6, d->xmat + 9 * link6);
  const Eigen::Isometry3d T_world_ee = pose(d->site_xpos + 3 * site, d->site_xmat + 9 * site);
  mj_deleteData(d);
  return T_link6_hand(g).inverse() * T_world_link6.inverse() * T_world_ee;
}

// The chain from the world to link_6 read off the model once: per body its fixed offset from the
// parent and, for the six arm bodies, the hinge (anchor and axis in the body frame). Forward
// kinematics and the Jacobian of the arm alone then cost six rotations, where mj_kinematics walks
// every body of the world (field, box, ten objects) and mj_jac needs mj_comPos too: step VII's
// IK spends its time there (bench/BENCHMARKS.md). The same operations as MuJoCo's, in
// the same order up to rounding; tests/sim/test_arm.cc (ChainKinematicsAgreesWith...) compares.
struct ArmChain {
  struct Link {
    Eigen::Vector3d pos;     // body_pos: origin in the parent body's frame
    Eigen::Quaterniond rot;  // body_quat
    int joint = -1;          // arm joint index 0..5 of this body's hinge, or -1 (fixed)
    Eigen::Vector3d anchor = Eigen::Vector3d::Zero(), axis = Eigen::Vector3d::UnitZ();
    double qpos0 = 0;  // the hinge's reference angle (MuJoCo rotates by q - qpos0)
  };
  Eigen::Isometry3d T_world_root;  // the fixed pose of the first chain body's parent
  std::vector<Link> links;         // root side first, link_6 last

  // T_world_link6 and, if anchors != nullptr, the world anchors and axes of the six hinges.
  Eigen::Isometry3d forward(const JointVector& q, Eigen::Vector3d* anchors,
                            Eigen::Vector3d* axes) const {
    Eigen::Quaterniond R(T_world_root.linear());
    Eigen::Vector3d x = T_world_root.translation();
    for (const Link& l : links) {
      x = x + R * l.pos;
      R = R * l.rot;
      if (l.joint >= 0) {
        const Eigen::Vector3d a = R * l.anchor + x, w = R * l.axis;
        if (anchors) {
          anchors[l.joint] = a;
          axes[l.joint] = w;
        }
        R = R * Eigen::Quaterniond(Eigen::AngleAxisd(q[l.joint] - l.qpos0, l.axis));
        R.normalize();
        x = a - R * l.anchor;
      }
    }
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = R.toRotationMatrix();
    T.translation() = x;
    return T;
  }
};

ArmChain read_chain(const mjModel* m, const mjData* d, const ArmAddresses& a) {
  ArmChain c;
  int jidx[6];
  for (int j = 0; j < 6; ++j) jidx[j] = m->dof_jntid[a.dof[j]];
  std::vector<int> bodies;
  for (int b = a.link6_body; b > 0; b = m->body_parentid[b]) {
    for (int k = 0; k < m->body_jntnum[b]; ++k)
      if (std::find(jidx, jidx + 6, m->body_jntadr[b] + k) == jidx + 6)
        throw Error("arm: the chain to link_6 moves with a joint that is not an arm joint");
    if (m->body_jntnum[b] > 1) throw Error("arm: a chain body with more than one joint");
    bodies.push_back(b);
  }
  // The root: everything above the body of the first arm joint is fixed in the world.
  std::reverse(bodies.begin(), bodies.end());
  size_t first = 0;
  while (first < bodies.size() && m->body_jntnum[bodies[first]] == 0) ++first;
  if (first == bodies.size()) throw Error("arm: no joint between the world and link_6");
  const int root = m->body_parentid[bodies[first]];
  c.T_world_root = Eigen::Isometry3d::Identity();
  c.T_world_root.translation() =
      Eigen::Vector3d(d->xpos[3 * root], d->xpos[3 * root + 1], d->xpos[3 * root + 2]);
  c.T_world_root.linear() = Eigen::Quaterniond(d->xquat[4 * root], d->xquat[4 * root + 1],
                                               d->xquat[4 * root + 2], d->xquat[4 * root + 3])
                                .toRotationMatrix();
  int seen = 0;
  for (size_t i = first; i < bodies.size(); ++i) {
    const int b = bodies[i];
    ArmChain::Link l;
    l.pos = Eigen::Vector3d(m->body_pos[3 * b], m->body_pos[3 * b + 1], m->body_pos[3 * b + 2]);
    l.rot = Eigen::Quaterniond(m->body_quat[4 * b], m->body_quat[4 * b + 1],
                               m->body_quat[4 * b + 2], m->body_quat[4 * b + 3]);
    if (m->body_jntnum[b] == 1) {
      const int jid = m->body_jntadr[b];
      if (m->jnt_type[jid] != mjJNT_HINGE) throw Error("arm: a chain joint that is not a hinge");
      l.joint = static_cast<int>(std::find(jidx, jidx + 6, jid) - jidx);
      l.anchor =
          Eigen::Vector3d(m->jnt_pos[3 * jid], m->jnt_pos[3 * jid + 1], m->jnt_pos[3 * jid + 2]);
      l.axis =
          Eigen::Vector3d(m->jnt_axis[3 * jid], m->jnt_axis[3 * jid + 1], m->jnt_axis[3 * jid + 2]);
      l.qpos0 = m->qpos0[m->jnt_qposadr[jid]];
      ++seen;
    }
    c.links.push_back(l);
  }
  if (seen != 6) throw Error("arm: expected the six arm joints between the world and link_6");
  return c;
}

// The reach bound (core/kinematics.h) of the chain: the anchors at the zero configuration give
// the first axis, the second anchor's circle, the links' lengths (fixed: each pair of successive
// anchors is rigid in one body) and the last anchor in the hand frame (it lies on the last hinge's
// axis, so the hinge does not move it). The IK accepts a pose within its position tolerance and
// angle tolerance, so the wrist of an accepted pose may sit that far (angle times the wrist's
// lever) from the target's: the bound is widened by both, and by a millimetre for rounding.
ReachBound reach_bound_of(const ArmChain& chain, const Eigen::Isometry3d& T_link6_hand,
                          const IkParams& p) {
  Eigen::Vector3d anchors[6], axes[6];
  const Eigen::Isometry3d T_world_hand =
      chain.forward(JointVector::Zero(), anchors, axes) * T_link6_hand;
  ReachBound b;
  b.axis_point = anchors[0];
  b.axis = axes[0].normalized();
  const Eigen::Vector3d v = anchors[1] - anchors[0];
  b.circle_height = v.dot(b.axis);
  b.circle_radius = (v - b.circle_height * b.axis).norm();
  b.wrist_in_hand = T_world_hand.inverse() * anchors[5];
  for (int k = 1; k < 5; ++k) b.max_distance += (anchors[k + 1] - anchors[k]).norm();
  b.max_distance += p.position_tolerance + p.angle_tolerance * b.wrist_in_hand.norm() + 0.001;
  return b;
}

struct ArmKinematics::Impl {
  std::unique_ptr<detail::QueryModel> q;  // MuJoCo's kinematics (IkParams::model_kinematics)
  const mjModel* m;
  mjData* d;
  ArmAddresses a;
  ArmChain chain;
  Eigen::Isometry3d T_link6_hand;
  IkParams p;
  JointVector lo, hi;
  std::vector<JointVector> starts;  // fixed pseudo-random starts, drawn once
  std::optional<JointVector> hint;  // a typical grasp configuration over the field (see below)
  ReachBound bound;

  // T_world_hand at q, and (if J) the hand origin's Jacobian.
  Eigen::Isometry3d hand(const JointVector& q, Jacobian* J) const {
    if (p.model_kinematics) {
      for (int j = 0; j < 6; ++j) d->qpos[a.qpos[j]] = q[j];
      mj_kinematics(m, d);
      const int b = a.link6_body;
      Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
      T.translation() = Eigen::Vector3d(d->xpos[3 * b], d->xpos[3 * b + 1], d->xpos[3 * b + 2]);
      T.linear() = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->xmat + 9 * b);
      T = T * T_link6_hand;
      if (J) {  // mj_jac needs xanchor/xaxis and the com-based quantities of mj_comPos
        mj_comPos(m, d);
        std::vector<mjtNum> jp(3 * m->nv), jr(3 * m->nv);
        mj_jac(m, d, jp.data(), jr.data(), T.translation().data(), a.link6_body);
        for (int r = 0; r < 3; ++r)
          for (int j = 0; j < 6; ++j) {
            (*J)(r, j) = jp[r * m->nv + a.dof[j]];
            (*J)(r + 3, j) = jr[r * m->nv + a.dof[j]];
          }
      }
      return T;
    }
    Eigen::Vector3d anchors[6], axes[6];
    const Eigen::Isometry3d T = chain.forward(q, anchors, axes) * T_link6_hand;
    if (J)
      for (int j = 0; j < 6; ++j) {
        J->block<3, 1>(0, j) = axes[j].cross(T.translation() - anchors[j]);
        J->block<3, 1>(3, j) = axes[j];
      }
    return T;
  }
};

ArmKinematics::ArmKinematics(const SceneModel& world, const GripperGeometry& g, const IkParams& p)
    : impl_(std::make_unique<Impl>()) {
  Impl& I = *impl_;
  I.q = std::make_unique<detail::QueryModel>(world.model());
  I.m = I.q->m;
  I.d = I.q->d;
  I.q->sync(world.data());
  I.a = arm_addresses(world);
  mj_kinematics(I.m, I.d);
  I.chain = read_chain(I.m, I.d, I.a);
  I.T_link6_hand = T_link6_hand(g);
  I.p = p;
  for (int j = 0; j < 6; ++j) {
    const int jid = I.m->dof_jntid[I.a.dof[j]];
    if (I.m->jnt_limited[jid]) {
      I.lo[j] = I.m->jnt_range[2 * jid];
      I.hi[j] = I.m->jnt_range[2 * jid + 1];
    } else {
      I.lo[j] = -std::numeric_limits<double>::infinity();
      I.hi[j] = std::numeric_limits<double>::infinity();
    }
  }
  I.bound = reach_bound_of(I.chain, I.T_link6_hand, p);
  Rng rng(12345, 1);  // fixed: the IK is a function of its inputs only
  for (int s = 1; s < std::max(1, p.starts); ++s) {
    JointVector q;
    for (int j = 0; j < 6; ++j) {
      const double lo = std::isfinite(I.lo[j]) ? I.lo[j] : 0.0;
      const double hi = std::isfinite(I.hi[j]) ? I.hi[j] : 2 * M_PI;
      q[j] = lo + (hi - lo) * rng.uniform();
    }
    I.starts.push_back(q);
  }
  // From the observing (candle) pose most grasp poses need many iterations, or fail and fall back
  // to the random starts. A top-down grasp over the field centre, solved once, is a start close to
  // nearly every grasp the detectors propose.
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear().col(0) = Eigen::Vector3d(0, 0, -1);
  T.linear().col(1) = Eigen::Vector3d(0, 1, 0);
  T.linear().col(2) = Eigen::Vector3d(-1, 0, 0);
  T.translation() = Eigen::Vector3d(0.05, 0, 0.12);
  I.hint = inverse(T, arm_joints(world));
}

ArmKinematics::~ArmKinematics() = default;

Eigen::Isometry3d ArmKinematics::forward(const JointVector& q) const {
  return impl_->hand(q, nullptr);
}

Jacobian ArmKinematics::jacobian(const JointVector& q) const {
  Jacobian J;
  impl_->hand(q, &J);
  return J;
}

JointVector ArmKinematics::lower() const { return impl_->lo; }
bool ArmKinematics::concurrent() const { return !impl_->p.model_kinematics; }
const ReachBound* ArmKinematics::reach_bound() const {
  return impl_->p.reach_bound ? &impl_->bound : nullptr;
}
JointVector ArmKinematics::upper() const { return impl_->hi; }

std::optional<JointVector> ArmKinematics::inverse(const Eigen::Isometry3d& T_world_hand,
                                                  const JointVector& current) const {
  const Impl& I = *impl_;
  std::optional<JointVector> best;
  double best_dist = std::numeric_limits<double>::infinity();
  const double lambda2 = I.p.damping * I.p.damping;
  // Starts: the current configuration, the hint, then the fixed random ones. The first two stop
  // the search when they converge (the nearest branch, or the usual one over the field).
  const int nstarts = std::max(1, I.p.starts) + 1;
  for (int s = 0; s < nstarts; ++s) {
    if (s == 1 && !I.hint) continue;
    JointVector q = s == 0 ? current : s == 1 ? *I.hint : I.starts[static_cast<size_t>(s - 2)];
    bool converged = false;
    for (int it = 0; it < I.p.max_iterations; ++it) {
      Jacobian J;
      const Eigen::Isometry3d T = I.hand(q, &J);
      Eigen::Matrix<double, 6, 1> e;
      e.head<3>() = T_world_hand.translation() - T.translation();
      const Eigen::AngleAxisd aa(T_world_hand.linear() * T.linear().transpose());
      e.tail<3>() = aa.angle() * aa.axis();
      if (e.head<3>().norm() < I.p.position_tolerance &&
          std::abs(aa.angle()) < I.p.angle_tolerance) {
        converged = true;
        break;
      }
      const Eigen::Matrix<double, 6, 6> A = J * J.transpose() + lambda2 * Jacobian::Identity();
      JointVector dq = J.transpose() * A.ldlt().solve(e);
      const double step = dq.cwiseAbs().maxCoeff();
      if (step > 0.3) dq *= 0.3 / step;  // keep steps small where the linearisation holds
      q += dq;
      for (int j = 0; j < 6; ++j) q[j] = std::clamp(q[j], I.lo[j], I.hi[j]);
    }
    if (!converged) continue;
    // Continuous joints: the equivalent angle nearest the current one.
    for (int j = 0; j < 6; ++j)
      if (!std::isfinite(I.lo[j])) q[j] = current[j] + std::remainder(q[j] - current[j], 2 * M_PI);
    const double dist = joint_distance(q, current);
    if (dist < best_dist) {
      best_dist = dist;
      best = q;
    }
    if (s <= 1) break;
  }
  return best;
}

}  // namespace vgrasp::world_model
