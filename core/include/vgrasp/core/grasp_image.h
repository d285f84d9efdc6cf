// Paper step VI's input: the grasp image of a candidate, as GPD builds it (ten Pas et al.;
// thesis §3.1.3; docs/sources.md §8). The points inside the hand's closing
// volume are expressed in the hand frame, scaled to the unit cube and projected onto three planes:
//   P1: approach × closing (looking along the hand axis),
//   P2: hand axis × closing (looking along the approach),
//   P3: hand axis × approach (looking along the closing direction).
// Each projection has 5 channels — |normal| x, y, z in the hand frame, depth, and shadow — so
// 15 channels of 60 × 60 (the 3-channel variant keeps P1's normals).
//
// The 17-channel variant (ours) adds what fails most often and the 15 channels cannot show, as
// the measured negatives are approach collisions and closings on nothing (docs/records/runs): the
// 15 channels plus two views of the corridor the open hand sweeps, in P1's plane (rows along the
// approach, columns along the closing direction) but reaching back from the fingertips to the
// palm's start at the pre-grasp pose (GripperGeometry::palm_x() - corridor) and through the
// wrist's height (±wrist_radius):
//   15: fill — points per pixel column / fill_saturation, capped at 1 (how full the closing region
//       is, and whatever stands in the corridor);
//   16: unknown — the share of the column's map-resolution samples no camera saw.
//
// The point variant (channels 4, ours; PointNetGPD's input, Liang et al. 2019, with the corridor):
// no projection at all but the mapped cloud's points inside the same corridor box (x from the
// palm's pre-grasp start to the fingertips, y across the open hand, z through the wrist's height),
// in the hand frame scaled to the box's unit cube, as a list of pixels x pixels points laid out
// row-major on the image grid: channels 0-2 the point's x, y, z; channel 3 the box's fill
// (points found / points listed, capped at 1; 0 for an empty box). More points than the list
// holds are subsampled evenly in the order the point grid visits them; fewer are repeated
// cyclically, so a network that pools over the list (1x1 convolutions, then a max over all pixels)
// sees a set.
//
// Where we depart from GPD, and why:
//  - normals are averaged per pixel (GPD blends them incrementally, so the last point dominates);
//  - depth is the mean normalised coordinate along the projection axis, 1 = nearest the viewer;
//  - the shadow channel is the map's unknown space inside the volume (voxels no camera saw), not
//    GPD's random extrusion of points along the camera ray: it is exact and needs no random draws;
//  - dilation (GPD: 3 × 3 per channel) fills empty pixels only, with the mean of their occupied
//    3 × 3 neighbours: a max filter would not commute with the mirror of P3's depth (v -> 1 - v)
//    that the training augmentation relies on; the mean does. Off by default for the shipped
//    model (models/classifier/README.md says what each choice bought).
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "vgrasp/core/candidates.h"
#include "vgrasp/core/cloud.h"
#include "vgrasp/core/gripper.h"
#include "vgrasp/core/occupancy_map.h"

namespace vgrasp {

// The point variant's list: kPointListSide^2 = 256 points (a PointNet on them costs about what
// the LeNet costs on 60 x 60 images; models/classifier/README.md).
inline constexpr int kPointListSide = 16;

struct GraspImageParams {
  int pixels = 60;              // paper §2.4 / GPD: 60 × 60
  int channels = 15;            // 15 (GPD's default), 3, 17 (15 + the corridor), 4 (points; above)
  double volume_height = 0.04;  // m along the hand axis (GPD image volume: |z| < 0.02)
  bool dilate = false;          // fill empty pixels from their 3 × 3 neighbours (see above)
  // The 17-channel corridor: m swept back from the palm (the pre-grasp distance, GraspMotion),
  // and the point count that fills a pixel.
  double corridor = 0.06;
  float fill_saturation = 4.f;
};

// The descriptor of one candidate: channel-major [channel][row][col], floats in [0, 1].
struct GraspImage {
  int channels = 0, pixels = 0;
  std::vector<float> data;
  float at(int c, int row, int col) const {
    return data[(static_cast<size_t>(c) * pixels + row) * pixels + col];
  }
};

// Reusable memory for GraspImageMaker::make_into, one per thread: an image's per-pixel sums take
// 300 KB, and fresh pages for every candidate cost about as much as filling them.
struct ImageScratch {
  std::vector<float> sums, samples;
};

// Builds grasp images for the candidates of one detection. `cloud`/`normals`: the mapped cloud and
// its outward normals (generate_candidates' normals_out); `map` supplies the shadow channel.
// Throws vgrasp::Error for a bad channel count or size, or normals that do not match the cloud.
class GraspImageMaker {
 public:
  GraspImageMaker(const Cloud& cloud, const std::vector<Eigen::Vector3f>& normals,
                  const OccupancyMap& map, const GripperGeometry& g,
                  const GraspImageParams& p = {});
  ~GraspImageMaker();
  GraspImage make(const GraspCandidate& c) const;
  // The same image written over out[0 .. image_size()), with `scratch` for the sums (the step VI
  // path: straight into the classifier's batch, no image allocated).
  void make_into(const GraspCandidate& c, float* out, ImageScratch& scratch) const;
  size_t image_size() const { return static_cast<size_t>(p_.channels) * p_.pixels * p_.pixels; }
  const GraspImageParams& params() const { return p_; }

 private:
  void corridor(const GraspCandidate& c, float* out, std::vector<float>& samples) const;
  void points(const GraspCandidate& c, float* out) const;
  struct Impl;
  std::unique_ptr<Impl> impl_;
  GraspImageParams p_;
};

}  // namespace vgrasp
