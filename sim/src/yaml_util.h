// Small helpers that read typed YAML fields and turn every mistake into one vgrasp::Error naming
// the file and the field. Private to sim/.
#pragma once

#include <yaml-cpp/yaml.h>

#include <Eigen/Geometry>
#include <filesystem>
#include <string>
#include <vector>

#include "vgrasp/core/error.h"

namespace vgrasp::sim::yu {

inline YAML::Node load_file(const std::string& path, const std::string& what) {
  if (!std::filesystem::exists(path)) throw input_error(path, "", what + " file not found");
  try {
    YAML::Node n = YAML::LoadFile(path);
    if (!n.IsMap()) throw input_error(path, "", "expected a YAML map at the top level");
    return n;
  } catch (const YAML::Exception& e) {
    throw input_error(path, "", "malformed YAML (" + std::string(e.what()) + ")");
  }
}

inline std::string key(const std::string& field, const std::string& k) {
  return field.empty() ? k : field + "." + k;
}

template <typename T>
T as(const YAML::Node& v, const std::string& file, const std::string& field, const char* expected) {
  try {
    return v.as<T>();
  } catch (const YAML::Exception&) {
    throw input_error(file, field, std::string("expected ") + expected);
  }
}

inline std::string get_string(const YAML::Node& n, const std::string& k, const std::string& file,
                              const std::string& field) {
  if (!n[k]) throw input_error(file, key(field, k), "missing (expected a string)");
  return as<std::string>(n[k], file, key(field, k), "a string");
}

inline std::string get_string(const YAML::Node& n, const std::string& k, const std::string& file,
                              const std::string& field, const std::string& def) {
  return n[k] ? as<std::string>(n[k], file, key(field, k), "a string") : def;
}

inline double get_double(const YAML::Node& n, const std::string& k, const std::string& file,
                         const std::string& field) {
  if (!n[k]) throw input_error(file, key(field, k), "missing (expected a number)");
  const double v = as<double>(n[k], file, key(field, k), "a number");
  if (!std::isfinite(v)) throw input_error(file, key(field, k), "expected a finite number");
  return v;
}

inline double get_double(const YAML::Node& n, const std::string& k, const std::string& file,
                         const std::string& field, double def) {
  return n[k] ? get_double(n, k, file, field) : def;
}

inline double positive(const YAML::Node& n, const std::string& k, const std::string& file,
                       const std::string& field) {
  const double v = get_double(n, k, file, field);
  if (!(v > 0.0)) throw input_error(file, key(field, k), "expected a positive number");
  return v;
}

inline int get_int(const YAML::Node& n, const std::string& k, const std::string& file,
                   const std::string& field, int def) {
  return n[k] ? as<int>(n[k], file, key(field, k), "an integer") : def;
}

inline bool get_bool(const YAML::Node& n, const std::string& k, const std::string& file,
                     const std::string& field, bool def) {
  return n[k] ? as<bool>(n[k], file, key(field, k), "true or false") : def;
}

inline std::vector<double> get_vec(const YAML::Node& n, const std::string& k,
                                   const std::string& file, const std::string& field, size_t len) {
  const std::string f = key(field, k);
  if (!n[k])
    throw input_error(file, f, "missing (expected a list of " + std::to_string(len) + " numbers)");
  if (!n[k].IsSequence() || n[k].size() != len)
    throw input_error(file, f, "expected a list of " + std::to_string(len) + " numbers");
  std::vector<double> v;
  for (const auto& x : n[k]) {
    const double d = as<double>(x, file, f, "numbers");
    if (!std::isfinite(d)) throw input_error(file, f, "expected finite numbers");
    v.push_back(d);
  }
  return v;
}

inline Eigen::Vector3d get_vec3(const YAML::Node& n, const std::string& k, const std::string& file,
                                const std::string& field) {
  auto v = get_vec(n, k, file, field, 3);
  return {v[0], v[1], v[2]};
}

inline Eigen::Vector3d get_vec3(const YAML::Node& n, const std::string& k, const std::string& file,
                                const std::string& field, const Eigen::Vector3d& def) {
  return n[k] ? get_vec3(n, k, file, field) : def;
}

// `pos: [x, y, z]` (m) and `euler: [r, p, y]` (rad, fixed axes X then Y then Z, like URDF rpy).
inline Eigen::Isometry3d get_pose(const YAML::Node& n, const std::string& file,
                                  const std::string& field) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = get_vec3(n, "pos", file, field, Eigen::Vector3d::Zero());
  const Eigen::Vector3d e = get_vec3(n, "euler", file, field, Eigen::Vector3d::Zero());
  T.linear() = (Eigen::AngleAxisd(e.z(), Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(e.y(), Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(e.x(), Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  return T;
}

}  // namespace vgrasp::sim::yu
