// Steps I–V of the paper in one call, for a set of frames: cloud → point types → v-cloud → map →
// candidates → key-point and visibility filters. Reports counts and timings per step. The
// classifier (VI) and the cost function (VII) follow in their own headers.
#pragma once

#include <memory>
#include <vector>

#include "vgrasp/core/candidates.h"
#include "vgrasp/core/occupancy_map.h"
#include "vgrasp/core/vcloud.h"
#include "vgrasp/core/visibility_filter.h"

namespace vgrasp {

struct PerceptionParams {
  // Step I crop: the field (0.3 m square, scenes/*.yaml) with room for the fingers around it,
  // from just below the table to 0.25 m above it.
  Workspace workspace{{-0.22, -0.22, -0.005}, {0.22, 0.22, 0.25}};
  VCloudParams vcloud;
  int max_gap = kDefaultMaxGap;
  MapParams map;
  CandidateParams candidates;
  VisibilityParams visibility;
  GripperGeometry gripper;
  bool apply_visibility_filters = true;  // false: the reference method (GPD) keeps all candidates
  void validate() const;                 // throws vgrasp::Error naming the bad parameter
};

struct PerceptionReport {
  size_t cloud_points = 0, vcloud_points = 0, mapped_cloud = 0, mapped_vcloud = 0;
  CandidateStats candidate_stats;
  int poses = 0;       // N: hand poses evaluated in step IV (candidate_stats.hands_evaluated)
  int candidates = 0;  // the collision-free hands among them
  FilterReport filters;
  int survivors = 0;  // what reaches step VI (= candidates without the v-cloud filters)
  double seconds_map = 0, seconds_candidates = 0, seconds_filters = 0, seconds_total = 0;
  // The paper's §4.6 share "of the total grasp candidates" fed to the classifier: over N.
  double survive_share() const { return poses ? double(survivors) / poses : 0.0; }
};

struct PerceptionResult {
  std::unique_ptr<OccupancyMap> map;
  Cloud mapped_cloud;
  std::vector<Eigen::Vector3f> normals;    // outward normals of mapped_cloud (for grasp images)
  std::vector<GraspCandidate> candidates;  // step IV output
  std::vector<GraspCandidate> survivors;   // after step V (all candidates if filters are off)
  PerceptionReport report;
};

PerceptionResult perceive(const std::vector<Frame>& frames, const PerceptionParams& p, Rng& rng);

}  // namespace vgrasp
