#include "vgrasp/hardware/hardware_config.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>

#include "vgrasp/core/error.h"

namespace fs = std::filesystem;

namespace vgrasp::hardware {
namespace {

template <typename T>
T get(const YAML::Node& n, const std::string& file, const std::string& field, const T& def) {
  const YAML::Node v = n[field];
  if (!v) return def;
  try {
    return v.as<T>();
  } catch (const std::exception&) {
    throw input_error(file, field, "has the wrong type");
  }
}

Eigen::Vector3d vec3(const YAML::Node& n, const std::string& file, const std::string& field,
                     const Eigen::Vector3d& def) {
  const YAML::Node v = n[field];
  if (!v) return def;
  if (!v.IsSequence() || v.size() != 3) throw input_error(file, field, "expected [x, y, z]");
  Eigen::Vector3d out;
  for (int i = 0; i < 3; ++i) {
    try {
      out[i] = v[i].as<double>();
    } catch (const std::exception&) {
      throw input_error(file, field, "expected [x, y, z] numbers");
    }
  }
  return out;
}

std::string resolve(const std::string& file, const std::string& p) {
  if (p.empty() || fs::path(p).is_absolute()) return p;
  return (fs::path(file).parent_path() / p).lexically_normal().string();
}

void positive(const std::string& file, const std::string& field, double v) {
  if (!(v > 0) || !std::isfinite(v)) throw input_error(file, field, "must be a positive number");
}

}  // namespace

void SafetyLimits::validate(const std::string& file) const {
  if (!(workspace_min.array() < workspace_max.array()).all())
    throw input_error(file, "safety.workspace_min", "must be below workspace_max in x, y and z");
  positive(file, "safety.max_joint_step", max_joint_step);
  positive(file, "safety.max_cartesian_step", max_cartesian_step);
  positive(file, "safety.max_joint_speed", max_joint_speed);
  if (max_joint_step > 1.0) throw input_error(file, "safety.max_joint_step", "must be <= 1 rad");
  if (max_cartesian_step > 0.1)
    throw input_error(file, "safety.max_cartesian_step", "must be <= 0.1 m");
}

HardwareConfig load_hardware_config(const std::string& path) {
  YAML::Node y;
  try {
    y = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw input_error(path, "", "cannot read the hardware configuration");
  } catch (const std::exception& e) {
    throw input_error(path, "", std::string("not valid YAML: ") + e.what());
  }
  if (!y.IsMap()) throw input_error(path, "", "expected a mapping");
  HardwareConfig c;
  c.file = path;
  c.scene = resolve(path, get<std::string>(y, path, "scene", ""));
  if (c.scene.empty()) throw input_error(path, "scene", "missing (the scene YAML of the set-up)");
  if (!fs::exists(c.scene)) throw input_error(path, "scene", "no such file: " + c.scene);
  c.background_seed = get<uint64_t>(y, path, "background_seed", 0);
  c.driver = get(y, path, "driver", c.driver);
  c.base_frame = get(y, path, "base_frame", c.base_frame);
  c.joint_prefix = get(y, path, "joint_prefix", c.joint_prefix);
  c.frame_timeout = get(y, path, "frame_timeout", c.frame_timeout);
  c.server_timeout = get(y, path, "server_timeout", c.server_timeout);
  c.action_timeout = get(y, path, "action_timeout", c.action_timeout);
  c.joint_state_timeout = get(y, path, "joint_state_timeout", c.joint_state_timeout);
  c.finger_open = get(y, path, "finger_open", c.finger_open);
  c.finger_closed = get(y, path, "finger_closed", c.finger_closed);
  c.finger_preshape = get(y, path, "finger_preshape", c.finger_preshape);
  c.empty_share = get(y, path, "empty_share", c.empty_share);
  c.confirm_first_motion = get(y, path, "confirm_first_motion", c.confirm_first_motion);
  for (const char* f : {"frame_timeout", "server_timeout", "action_timeout", "joint_state_timeout"})
    positive(path, f, get(y, path, f, 1.0));
  if (c.finger_open < 0 || !(c.finger_closed > c.finger_open) || c.finger_closed > 7000)
    throw input_error(path, "finger_closed",
                      "expected 0 <= finger_open < finger_closed <= 7000 turns (KG-2)");
  if (!(c.finger_preshape >= c.finger_open && c.finger_preshape < c.finger_closed))
    throw input_error(path, "finger_preshape",
                      "expected finger_open <= finger_preshape < finger_closed turns");
  if (!(c.empty_share > 0.5 && c.empty_share < 1))
    throw input_error(path, "empty_share", "expected a share in (0.5, 1)");
  const YAML::Node cams = y["cameras"];
  if (!cams || !cams.IsSequence() || cams.size() == 0)
    throw input_error(path, "cameras", "expected a list of cameras (name, topics, calibration)");
  for (size_t i = 0; i < cams.size(); ++i) {
    const std::string f = "cameras[" + std::to_string(i) + "]";
    RosCameraConfig rc;
    if (cams[i]["name"]) rc.name = cams[i]["name"].as<std::string>();
    if (cams[i]["depth_topic"]) rc.depth_topic = cams[i]["depth_topic"].as<std::string>();
    if (cams[i]["info_topic"]) rc.info_topic = cams[i]["info_topic"].as<std::string>();
    if (!cams[i]["calibration"])
      throw input_error(path, f + ".calibration", "missing (a file from `vgrasp calibrate`)");
    rc.calibration = resolve(path, cams[i]["calibration"].as<std::string>());
    c.cameras.push_back(rc);
  }
  if (const YAML::Node s = y["safety"]) {
    c.safety.workspace_min = vec3(s, path, "workspace_min", c.safety.workspace_min);
    c.safety.workspace_max = vec3(s, path, "workspace_max", c.safety.workspace_max);
    c.safety.max_joint_step = get(s, path, "max_joint_step", c.safety.max_joint_step);
    c.safety.max_cartesian_step = get(s, path, "max_cartesian_step", c.safety.max_cartesian_step);
    c.safety.max_joint_speed = get(s, path, "max_joint_speed", c.safety.max_joint_speed);
  }
  c.safety.validate(path);
  return c;
}

}  // namespace vgrasp::hardware
