// A scene = a background (paper Fig. 12: steps, pillars, table top), the rig of Fig. 13 (robot
// base, cameras, drop box) and how a round's objects are drawn and settled. Everything comes from
// YAML (scenes/*.yaml); nothing about the set-up is hard-coded.
#pragma once

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "vgrasp/sim/depth_noise.h"

namespace vgrasp::sim {

struct CameraSpec {
  std::string name;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // world, m
  Eigen::Vector3d target = Eigen::Vector3d::Zero();    // the point the optical axis goes through
  double fovy = 58.0 * M_PI / 180.0;                   // rad; D435 depth vertical FOV (facts §3.1)
  int width = 848;                                     // px; D435's best depth mode (facts §3.1)
  int height = 480;
  // Optical-frame pose (REP 103: z forward, x right, y down) looking from position at target.
  Eigen::Isometry3d T_world_cam() const;
};

struct Background {
  enum class Type { Steps, Pillars, TableTop };
  Type type = Type::TableTop;
  int cells_x = 3, cells_y = 3;                 // grid over the field
  Eigen::Vector3d block = {0.09, 0.09, 0.025};  // one wooden block, full extents, m
  int min_layers = 0, max_layers = 3;           // steps: planks stacked per cell
  double min_height = 0.04, max_height = 0.12;  // pillars: standing block height range, m
  double empty_probability = 0.2;               // pillars: a cell left without a pillar
};

struct DropBox {
  Eigen::Vector3d center = {0.35, -0.35, 0.0};  // world, m (bottom centre)
  Eigen::Vector3d inner = {0.16, 0.16, 0.08};   // inner extents, m
  double wall = 0.006;                          // m
};

struct SettleParams {
  double drop_clearance = 0.04;   // m above the highest background surface
  double drop_spacing = 0.05;     // m between successive drop heights
  double max_time = 4.0;          // s of simulated time per settling attempt
  double rest_time = 0.25;        // s: the window over which an object must not move
  double rest_motion = 0.0005;    // m: largest displacement over the window that counts as rest
  double rest_angle = 0.01;       // rad: largest rotation over the window that counts as rest
  int max_redrops = 8;            // per object: attempts to bring a stray back into the field
  double linear_damping = 0.01;   // N s/m on object free joints while settling only
  double angular_damping = 2e-3;  // N m s/rad on object free joints while settling only
};

struct SceneConfig {
  std::string file;                      // the YAML it came from
  std::string name;                      // "steps", "pillars", "tabletop", ...
  std::string pool_file;                 // absolute
  std::string robot_file;                // absolute MJCF of the arm
  std::string hand_file;                 // absolute MJCF of the free-floating gripper (labelling)
  int objects_per_round = 10;            // paper §4.2
  Eigen::Vector2d field = {0.30, 0.30};  // field extents about O_f, m
  double table_half = 0.7;               // table half side, m
  Background background;
  Eigen::Isometry3d T_world_base = Eigen::Isometry3d::Identity();
  std::vector<double> park_qpos;  // arm joints while observing (rad)
  std::vector<CameraSpec> cameras;
  DropBox box;
  SettleParams settle;
  NoiseParams noise;
  double timestep = 0.002;  // s
};

// Loads a scene YAML (and the rig file it names). Relative paths are taken from the file's folder.
// Throws vgrasp::Error naming the file and field of any mistake.
SceneConfig load_scene(const std::string& path);

// Keeps the first `n` cameras of the rig (1 = camera 1 only, as the paper's single-camera runs).
void use_cameras(SceneConfig& cfg, int n);

}  // namespace vgrasp::sim
