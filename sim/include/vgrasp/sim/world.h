// The simulated world of one round: the Mico2 + KG-2 on its base, a background generated from a
// seed, the drop box, the cameras of the rig, and the round's objects dropped into the field and
// settled by physics. It owns the MuJoCo model and data; MuJoCo's headers stay out of this header.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "vgrasp/sim/object_pool.h"
#include "vgrasp/sim/scene_config.h"

struct mjModel_;
struct mjData_;
typedef struct mjModel_ mjModel;
typedef struct mjData_ mjData;

namespace vgrasp::sim {

struct PlacedObject {
  std::string name;
  int id = 0;          // 1-based object id, as in Frame::object_id
  int pool_index = 0;  // index into ObjectPool::objects
  int body = -1;       // MuJoCo body id
  int qpos_adr = -1;   // free joint addresses
  int qvel_adr = -1;
};

struct SettleReport {
  int redrops = 0;        // objects dropped again (left the field or never came to rest)
  double sim_time = 0.0;  // s of physics simulated while settling
  int attempts = 0;
};

struct WorldOptions {
  // Explicit object names instead of a random draw (tests, user experiments).
  std::vector<std::string> object_names;
  // Overrides SceneConfig::objects_per_round when >= 0 (0 = the empty field, for completeness).
  int num_objects = -1;
  bool settle = true;
  // The free-floating KG-2 (models/kg2_hand, driven by the mocap body `hand_target`) instead of the
  // arm: the copy of a scene in which grasps are labelled by simulation (issue 4).
  bool free_hand = false;
  // Raw MJCF added to <asset> and <worldbody> (file paths absolute): props for tests and tools,
  // e.g. the printed calibration board (hardware/calibration.h). Never collides with the round.
  std::string extra_assets, extra_bodies;
};

// Everything that evolves in a World: restore() puts the physics back exactly as snapshot() saw it.
struct WorldState {
  std::vector<double> qpos, qvel, act, ctrl, mocap_pos, mocap_quat;
  double time = 0;
};

class World {
 public:
  World(const SceneConfig& cfg, const ObjectPool& pool, uint64_t seed,
        const WorldOptions& opt = {});
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;
  World(World&&) noexcept;
  World& operator=(World&&) noexcept;

  const mjModel* model() const;
  mjData* data() const;
  const SceneConfig& config() const;
  uint64_t seed() const;
  const std::string& mjcf() const;  // the composed model, for debugging (`--dump-mjcf`)

  const std::vector<PlacedObject>& objects() const;
  // 0 for anything that is not a placed object, else the object's 1-based id.
  int object_of_geom(int geom) const;
  Eigen::Isometry3d object_pose(const PlacedObject& o) const;
  // Puts an object at rest at a pose (e.g. copied from another World of the same round).
  void set_object_pose(const PlacedObject& o, const Eigen::Isometry3d& T_world_obj);
  const SettleReport& settle_report() const;

  // Steps the physics until every object rests inside the field, re-dropping strays. Throws
  // vgrasp::Error if that fails after SettleParams::max_redrops rounds.
  void settle();
  // Largest penetration (m, >= 0) between two placed objects in the current contacts.
  double max_object_penetration() const;
  bool object_in_field(const PlacedObject& o) const;
  // Highest top surface of the background (table = 0), m.
  double background_top() const;
  int camera_id(const std::string& name) const;  // throws if unknown
  WorldState snapshot() const;
  void restore(const WorldState& s);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vgrasp::sim
