// The simulated world of one round: the scene model (world_model/scene_model.h: arm, field,
// background, box, cameras, the round's objects) with physics — the objects dropped into the field
// and settled, snapshots and restores, object poses set by hand. MuJoCo's headers stay out.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "vgrasp/world_model/scene_model.h"

namespace vgrasp::sim {

using world_model::PlacedObject;

struct SettleReport {
  int redrops = 0;        // objects dropped again (left the field or never came to rest)
  double sim_time = 0.0;  // s of physics simulated while settling
  int attempts = 0;
};

struct WorldOptions : world_model::SceneModelOptions {
  bool settle = true;
};

// Everything that evolves in a World: restore() puts the physics back exactly as snapshot() saw it.
struct WorldState {
  std::vector<double> qpos, qvel, act, ctrl, mocap_pos, mocap_quat;
  double time = 0;
};

// A scene model that steps: everything that plans on a SceneModel plans on a World as it is now.
class World : public world_model::SceneModel {
 public:
  World(const world_model::SceneConfig& cfg, const world_model::ObjectPool& pool, uint64_t seed,
        const WorldOptions& opt = {});
  ~World() override;
  World(World&&) noexcept;
  World& operator=(World&&) noexcept;

  // Puts an object at rest at a pose (e.g. copied from another World of the same round).
  void set_object_pose(const PlacedObject& o, const Eigen::Isometry3d& T_world_obj);
  const SettleReport& settle_report() const;

  // Steps the physics until every object rests inside the field, re-dropping strays. Throws
  // vgrasp::Error if that fails after SettleParams::max_redrops rounds.
  void settle();
  // Largest penetration (m, >= 0) between two placed objects in the current contacts.
  double max_object_penetration() const;
  bool object_in_field(const PlacedObject& o) const;
  WorldState snapshot() const;
  void restore(const WorldState& s);

 private:
  struct Impl;
  struct Settling;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vgrasp::sim
