// Step I of the paper (Fig. 3): frames from one or more cameras become one cloud in the world
// frame. Each point remembers the camera and pixel it came from, so later steps (point types,
// v-cloud) can go back to the image neighbourhood.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "vgrasp/core/frame.h"

namespace vgrasp {

struct Cloud {
  std::vector<Eigen::Vector3f> points;  // world frame, metres
  std::vector<uint8_t> camera;          // index of the frame in the input list
  std::vector<uint32_t> pixel;          // v * width + u in that frame

  size_t size() const { return points.size(); }
  void clear() {
    points.clear();
    camera.clear();
    pixel.clear();
  }
};

// Axis-aligned box in the world frame; points outside are dropped.
struct Workspace {
  Eigen::Vector3d min{-1e9, -1e9, -1e9};
  Eigen::Vector3d max{1e9, 1e9, 1e9};
  bool contains(const Eigen::Vector3f& p) const {
    return p.x() >= min.x() && p.y() >= min.y() && p.z() >= min.z() && p.x() <= max.x() &&
           p.y() <= max.y() && p.z() <= max.z();
  }
};

// Appends the valid pixels of `f` (tagged with camera index `cam`) that fall inside `ws`.
void append_frame(const Frame& f, uint8_t cam, const Workspace& ws, Cloud& out);

// All frames into one cloud; validates each frame first.
Cloud frames_to_cloud(const std::vector<Frame>& frames, const Workspace& ws = {});

}  // namespace vgrasp
