// Which object the KG-2 holds: one touched by both fingers (proximal link or distal pad of each).
// Shared by the physics labels and grasp execution. Internal to sim/ (includes MuJoCo).
#pragma once

#include <mujoco/mujoco.h>

#include <cstring>

#include "vgrasp/sim/world.h"

namespace vgrasp::sim::detail {

// 1 or 2 for a geom on finger 1 or 2 of the KG-2, 0 otherwise.
inline int finger_of_geom(const mjModel* m, int geom) {
  const char* b = mj_id2name(m, mjOBJ_BODY, m->geom_bodyid[geom]);
  if (!b) return 0;
  if (!std::strcmp(b, "finger_1") || !std::strcmp(b, "finger_tip_1")) return 1;
  if (!std::strcmp(b, "finger_2") || !std::strcmp(b, "finger_tip_2")) return 2;
  return 0;
}

inline bool touched_by_both_fingers(const World& world, int object_id) {
  const mjModel* m = world.model();
  const mjData* d = world.data();
  bool f[3] = {false, false, false};
  for (int i = 0; i < d->ncon; ++i) {
    const mjContact& con = d->contact[i];
    for (int side = 0; side < 2; ++side) {
      const int mine = side ? con.geom2 : con.geom1, other = side ? con.geom1 : con.geom2;
      if (world.object_of_geom(other) != object_id) continue;
      f[finger_of_geom(m, mine)] = true;
    }
  }
  return f[1] && f[2];
}

// The first object (by id) touched by both fingers, 0 if none.
inline int held_object(const World& world) {
  for (const auto& o : world.objects())
    if (touched_by_both_fingers(world, o.id)) return o.id;
  return 0;
}

}  // namespace vgrasp::sim::detail
