// The hold test (issue 5): every object of the pool, grasped from above across its narrowest
// horizontal extent, is lifted and carried by the arm to the box along the executor's transport
// path at the planned speed. Reports per object how far it slid in the fingers between closing and
// release and whether it arrived; the contact recipe it checks is documented in
// models/mico2_kg2/README.md ("Contact recipe"). Users of MuJoCo grippers most often report held
// objects creeping or slipping out: this keeps that visible.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

#include <Eigen/Eigenvalues>

#include "vgrasp/core/error.h"
#include "vgrasp/sim/grasp_execution.h"
#include "vgrasp/sim/ground_truth.h"
#include "vgrasp/sim/world.h"

using namespace vgrasp;
using namespace vgrasp::sim;
using namespace vgrasp::world_model;

TEST(Hold, PoolObjectsStayInTheFingersAlongTheTransportPath) {
  SceneConfig cfg = load_scene(std::string(VGRASP_SOURCE_DIR) + "/scenes/tabletop.yaml");
  const ObjectPool pool = load_pool(cfg.pool_file);
  const GripperGeometry g;
  int tried = 0, arrived = 0, skipped = 0;
  std::vector<double> slips, arrived_slips;
  std::printf("%-16s %-24s %9s %8s\n", "object", "outcome", "slip mm", "width mm");
  for (size_t k = 0; k < pool.objects.size(); ++k) {
    const ObjectSpec& spec = pool.objects[k];
    if (spec.kind() != ObjectSpec::Kind::Primitives) {
      ++skipped;
      continue;
    }
    WorldOptions o;
    o.object_names = {spec.name};
    World w(cfg, pool, 7 + k, o);
    const PlacedObject& obj = w.objects()[0];
    // Move the settled object (same orientation) to a point the arm reaches straight down.
    Eigen::Isometry3d T = w.object_pose(obj);
    T.translation().x() = 0.06;
    T.translation().y() = 0.0;
    w.set_object_pose(obj, T);
    SurfaceSamples s;
    sample_surface(spec, w.object_pose(obj), obj.id, 0.002, s);
    Eigen::Vector3d lo(1e9, 1e9, 1e9), hi(-1e9, -1e9, -1e9);
    Eigen::Vector2d mean(0, 0);
    for (const auto& p : s.points) {
      lo = lo.cwiseMin(p.cast<double>());
      hi = hi.cwiseMax(p.cast<double>());
      mean += p.head<2>().cast<double>();
    }
    mean /= static_cast<double>(s.points.size());
    Eigen::Matrix2d C = Eigen::Matrix2d::Zero();
    for (const auto& p : s.points) {
      const Eigen::Vector2d d = p.head<2>().cast<double>() - mean;
      C += d * d.transpose();
    }
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(C);
    const Eigen::Vector2d minor = es.eigenvectors().col(0);
    double width = 0;
    {
      double a = 1e9, b = -1e9;
      for (const auto& p : s.points) {
        const double t = minor.dot(p.head<2>().cast<double>());
        a = std::min(a, t);
        b = std::max(b, t);
      }
      width = b - a;
    }
    const Eigen::Vector2d c2 = 0.5 * (lo.head<2>() + hi.head<2>());
    Eigen::Isometry3d H = Eigen::Isometry3d::Identity();
    H.linear().col(0) = Eigen::Vector3d(0, 0, -1);
    H.linear().col(1) = Eigen::Vector3d(minor.x(), minor.y(), 0);
    H.linear().col(2) = H.linear().col(0).cross(H.linear().col(1));
    // Fingertips 3 cm into the object, or 8 mm above the table for a low one.
    const double tip_z = std::max(lo.z() + 0.008, hi.z() - 0.03);
    H.translation() = Eigen::Vector3d(c2.x(), c2.y(), tip_z + g.depth);
    if (width > g.max_aperture - 0.005) {
      std::printf("%-16s %-24s %9s %8.0f\n", spec.name.c_str(), "wider than the hand", "-",
                  1000 * width);
      ++skipped;
      continue;
    }
    const ExecutionResult r = execute_grasp(w, H, g, 1);
    ++tried;
    const bool ok = r.outcome == bench::Outcome::Success;
    arrived += ok;
    if (r.held) slips.push_back(r.slip);
    if (ok) arrived_slips.push_back(r.slip);
    std::printf("%-16s %-24s %9.1f %8.0f\n", spec.name.c_str(), outcome_name(r.outcome),
                r.held ? 1000 * r.slip : -1.0, 1000 * width);
  }
  std::sort(slips.begin(), slips.end());
  std::sort(arrived_slips.begin(), arrived_slips.end());
  const double median = slips.empty() ? 0 : slips[slips.size() / 2];
  const double worst = slips.empty() ? 0 : slips.back();
  std::printf(
      "hold test: %d of %d grasped objects reached the box; slip median %.1f mm, worst "
      "%.1f mm; %d skipped (no top grasp or not a primitive object)\n",
      arrived, tried, 1000 * median, 1000 * worst, skipped);
  const double worst_arrived = arrived_slips.empty() ? 1e9 : arrived_slips.back();
  std::printf("hold test: worst slip of an object that arrived %.1f mm\n", 1000 * worst_arrived);
  // Measured with the pre-shaped hand (issue 13), 2026-12-18: 28 of 31 arrive, slip median
  // 3.3 mm, the worst slip of an object that arrived 71.5 mm (one that turned in the fingers);
  // the bounds sit one object, ~1 mm and ~8 mm from that (the run is deterministic; the margin
  // is for another CPU's floating point).
  ASSERT_EQ(tried, 31);
  EXPECT_GE(arrived, 27) << "simple top grasps were lost";
  EXPECT_LT(median, 0.0045) << "held objects creep in the fingers";
  EXPECT_LT(worst_arrived, 0.08) << "an object that arrived slid far in the fingers";
}
