// Paper §2.5, Table 1, Fig. 8: the type of every valid depth pixel, from its four neighbours.
// A neighbour whose depth is larger than the pixel's by more than the threshold d "opens" that
// direction (the 'o' cells of Table 1). The four bits (left, right, up, down) give the 16 types.
//
// Invalid (NaN) neighbours: a real D435 drops pixels along silhouettes (sim/depth_noise.h), so the
// neighbour in a direction is the first valid pixel within `max_gap` steps. If there is none (a
// wider hole, or the image border), the direction stays closed: nothing was seen there, and the
// v-cloud must not claim that space as visible. A pixel with no valid neighbour at all is a
// surface point (its line pattern only covers its own ray).
#pragma once

#include <cstdint>
#include <string_view>
#include <vector>

#include "vgrasp/core/frame.h"

namespace vgrasp {

// Bit flags of the open directions, in image terms: left = u-1 (X-), right = u+1 (X+),
// up = v-1 (Y-), down = v+1 (Y+).
enum Open : uint8_t { kLeft = 1, kRight = 2, kUp = 4, kDown = 8 };

// The 16 types of Table 1, valued by their open-direction bits. kInvalid marks pixels with no
// depth.
enum class PointType : uint8_t {
  Surface = 0,
  LeftEdge = kLeft,
  RightEdge = kRight,
  UpEdge = kUp,
  DownEdge = kDown,
  VerticalSpine = kLeft | kRight,
  HorizontalSpine = kUp | kDown,
  LeftUpCorner = kLeft | kUp,
  LeftDownCorner = kLeft | kDown,
  RightUpCorner = kRight | kUp,
  RightDownCorner = kRight | kDown,
  UpTip = kLeft | kRight | kUp,
  DownTip = kLeft | kRight | kDown,
  LeftTip = kLeft | kUp | kDown,
  RightTip = kRight | kUp | kDown,
  Noise = kLeft | kRight | kUp | kDown,
  Invalid = 0xFF,
};

std::string_view name(PointType t);

// Depth threshold d: "kept slightly bigger than the thickness of the v-cloud (l)" (paper §2.5);
// Fig. 8 quotes d = 0.07 m. Default l = 0.07 m (paper §2.4), so d = 0.075 m.
inline constexpr double kDefaultDepthThreshold = 0.075;

// Invalid pixels skipped when looking for a neighbour (see above).
inline constexpr int kDefaultMaxGap = 3;

// Types of every pixel of `f`, row-major like its depth; Invalid where depth is not valid.
std::vector<PointType> classify_points(const Frame& f, double d = kDefaultDepthThreshold,
                                       int max_gap = kDefaultMaxGap);

}  // namespace vgrasp
