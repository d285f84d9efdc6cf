#include "vgrasp/core/point_types.h"

#include <cmath>

#include "vgrasp/core/error.h"

namespace vgrasp {

std::string_view name(PointType t) {
  switch (t) {
    case PointType::Surface:
      return "surface";
    case PointType::LeftEdge:
      return "left edge";
    case PointType::RightEdge:
      return "right edge";
    case PointType::UpEdge:
      return "up edge";
    case PointType::DownEdge:
      return "down edge";
    case PointType::VerticalSpine:
      return "vertical-spine edge";
    case PointType::HorizontalSpine:
      return "horizontal-spine edge";
    case PointType::LeftUpCorner:
      return "left-up corner";
    case PointType::LeftDownCorner:
      return "left-down corner";
    case PointType::RightUpCorner:
      return "right-up corner";
    case PointType::RightDownCorner:
      return "right-down corner";
    case PointType::UpTip:
      return "up tip";
    case PointType::DownTip:
      return "down tip";
    case PointType::LeftTip:
      return "left tip";
    case PointType::RightTip:
      return "right tip";
    case PointType::Noise:
      return "noise";
    case PointType::Invalid:
      return "invalid";
  }
  return "invalid";
}

std::vector<PointType> classify_points(const Frame& f, double d) {
  if (!(d > 0.0) || !std::isfinite(d))
    throw Error("point types: depth threshold d must be positive");
  const int W = f.K.width, H = f.K.height;
  std::vector<PointType> out(f.depth.size(), PointType::Invalid);
  const float df = static_cast<float>(d);
  // NaN compares false, so an invalid neighbour never opens a direction.
  auto deeper = [&](float zn, float z) { return zn - z > df; };
  for (int v = 0; v < H; ++v) {
    const float* row = f.depth.data() + static_cast<size_t>(v) * W;
    const float* up = v > 0 ? row - W : nullptr;
    const float* down = v + 1 < H ? row + W : nullptr;
    for (int u = 0; u < W; ++u) {
      const float z = row[u];
      if (!(z > 0.f) || !std::isfinite(z)) continue;
      uint8_t bits = 0;
      if (u > 0 && deeper(row[u - 1], z)) bits |= kLeft;
      if (u + 1 < W && deeper(row[u + 1], z)) bits |= kRight;
      if (up && deeper(up[u], z)) bits |= kUp;
      if (down && deeper(down[u], z)) bits |= kDown;
      out[static_cast<size_t>(v) * W + u] = static_cast<PointType>(bits);
    }
  }
  return out;
}

}  // namespace vgrasp
