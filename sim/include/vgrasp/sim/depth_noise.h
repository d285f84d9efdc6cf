// A D435-like depth noise model (facts §3.1), seeded and switchable:
//  - axial noise sigma(z) = z^2 * subpixel / (f_px * baseline) (Intel's RMS formula);
//  - invalid pixels at depth discontinuities (stereo matching fails at silhouettes);
//  - random holes;
//  - the 1 mm quantisation of the 16UC1 millimetre stream realsense-ros publishes;
//  - the valid range (no depth closer than min_depth or beyond max_depth).
#pragma once

#include <cstdint>

#include "vgrasp/core/frame.h"

namespace vgrasp::sim {

struct NoiseParams {
  bool enabled = true;
  double subpixel = 0.08;           // px; "commonly used typical value" (facts §3.1)
  double baseline = 0.050;          // m; D435 stereo baseline (facts §3.1)
  double edge_jump = 0.02;          // m; a neighbour this much farther or nearer marks an edge
  double edge_dropout = 0.5;        // probability an edge pixel is invalid
  double hole_probability = 0.002;  // probability any pixel is invalid
  double quantum = 0.001;           // m; 16UC1 millimetres
  double min_depth = 0.175;         // m; MinZ at 848 px (facts §3.1, derived)
  double max_depth = 3.0;           // m
  // The formula's sigma at depth z for focal length f_px.
  double sigma(double z, double f_px) const { return z * z * subpixel / (f_px * baseline); }
};

// Applies the model in place to an ideal depth frame. Deterministic in (seed, stream).
// With enabled=false only the valid-range clip is applied.
void apply_depth_noise(Frame& f, const NoiseParams& p, uint64_t seed, uint64_t stream);

}  // namespace vgrasp::sim
