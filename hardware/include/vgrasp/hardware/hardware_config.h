// The hardware backend's configuration (a YAML file; docs in hardware/README.md): which scene
// describes the real set-up (the arm's base, park pose, drop box and background used for planning
// and collision checks), the camera topics and their calibration files, the kinova-ros driver's
// namespace, timeouts and the safety limits.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

namespace vgrasp::hardware {

struct RosCameraConfig {
  std::string name = "camera1";
  // realsense-ros defaults (facts §3.2): depth 16UC1 in millimetres, rectified.
  std::string depth_topic = "/camera/depth/image_rect_raw";
  std::string info_topic = "/camera/depth/camera_info";
  std::string calibration;  // JSON from `vgrasp calibrate` (T_world_cam of the optical frame)
};

struct SafetyLimits {
  // Box in the world frame that every commanded hand position must stay inside (m).
  Eigen::Vector3d workspace_min{-0.60, -0.60, -0.01}, workspace_max{0.60, 0.60, 0.70};
  double max_joint_step = 0.35;      // rad: joint goals are sent as waypoints at most this apart
  double max_cartesian_step = 0.03;  // m: tool-pose goals are split into steps at most this long
  double max_joint_speed = 1.0;      // rad/s in out/joint_state above which the arm is stopped
  void validate(const std::string& file) const;
};

struct HardwareConfig {
  std::string file;   // the YAML it came from
  std::string scene;  // scene YAML (absolute): arm base, park pose, box, background, rig
  // The scene's backgrounds are generated from a seed; this one must reproduce the real blocks
  // (for a fixed real background, describe it in the scene YAML and any seed will do).
  uint64_t background_seed = 0;
  std::string driver = "/m1n6s200_driver";        // kinova-ros node namespace (facts §2)
  std::string base_frame = "m1n6s200_link_base";  // frame of tool-pose goals
  std::string joint_prefix = "m1n6s200_joint_";   // names in out/joint_state
  std::vector<RosCameraConfig> cameras;
  double frame_timeout = 2.0;        // s without a new depth frame -> fault
  double server_timeout = 5.0;       // s to find an action server or the stop service
  double action_timeout = 30.0;      // s for one goal's result -> cancel, stop, fault
  double joint_state_timeout = 1.0;  // s without out/joint_state -> fault
  // KG-2 finger positions in turns (facts §2: 0 open, about 6800 closed, tolerance 64).
  double finger_open = 0, finger_closed = 6800;
  // The pre-shape before the approach: the hand step IV models (sim/hand_frame.h kPreshapeCtrl,
  // 0.649 of 1.51 rad, mapped linearly onto the turns; check on the real hand that the pads'
  // inner faces are ~86 mm apart). Fully open, the KG-2's fingers splay beside the modelled ones.
  double finger_preshape = 2923;
  // Closing that ends above this share of finger_closed found nothing between the fingers.
  double empty_share = 0.95;
  bool confirm_first_motion = true;
  SafetyLimits safety;
};

// Throws vgrasp::Error naming the file and field of any mistake; relative paths are taken from
// the file's folder.
HardwareConfig load_hardware_config(const std::string& path);

}  // namespace vgrasp::hardware
