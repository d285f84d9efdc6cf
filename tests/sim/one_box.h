// One pool object alone on the table top (seed 11), with a hand pose across it computed from its
// primitive's size and pose: the known scene of the label and oracle tests.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>

#include "vgrasp/core/candidates.h"
#include "vgrasp/core/gripper.h"
#include "vgrasp/sim/world.h"

namespace vgrasp::test_scenes {

struct OneBox {
  world_model::SceneConfig cfg =
      world_model::load_scene(std::string(VGRASP_SOURCE_DIR) + "/scenes/tabletop.yaml");
  world_model::ObjectPool pool = world_model::load_pool(cfg.pool_file);
  std::unique_ptr<sim::World> world;
  GripperGeometry g;
  // `free_hand`: the free KG-2 instead of the arm (sim/physics_label.h).
  explicit OneBox(const std::string& object, bool free_hand = true) {
    sim::WorldOptions opt;
    opt.object_names = {object};
    opt.free_hand = free_hand;
    world = std::make_unique<sim::World>(cfg, pool, 11, opt);
  }
  // A top-down hand over the object's centre closing along its horizontal axis of half-size
  // `half`, fingertips `below` under its top.
  GraspCandidate top_down(double half, double below) const {
    const auto& o = world->objects()[0];
    const Eigen::Isometry3d T = world->object_pose(o);
    const world_model::ObjectSpec& spec = pool.objects[o.pool_index];
    const Eigen::Vector3d size = spec.parts[0].size;
    // The object's axis closest to vertical, and the horizontal one of the requested half-size.
    int up = 0;
    for (int k = 1; k < 3; ++k)
      if (std::fabs(T.linear().col(k).z()) > std::fabs(T.linear().col(up).z())) up = k;
    int across = -1;
    for (int k = 0; k < 3; ++k)
      if (k != up && std::fabs(size[k] - half) < 1e-9) across = k;
    EXPECT_GE(across, 0);
    Eigen::Vector3d y = T.linear().col(across);
    y.z() = 0;
    y.normalize();
    GraspCandidate c;
    const Eigen::Vector3d x(0, 0, -1);
    c.T_world_hand.linear().col(0) = x;
    c.T_world_hand.linear().col(1) = y;
    c.T_world_hand.linear().col(2) = x.cross(y);
    const double top = T.translation().z() + size[up];
    c.T_world_hand.translation() =
        Eigen::Vector3d(T.translation().x(), T.translation().y(), top - below + g.depth);
    return c;
  }
};

}  // namespace vgrasp::test_scenes
