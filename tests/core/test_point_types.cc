// Table 1 of the paper on synthetic depth images whose answers are known by construction.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>

#include "vgrasp/core/point_types.h"

using namespace vgrasp;

namespace {

// A 20 x 20 image of a background plane at 1.0 m.
Frame background(int W = 20, int H = 20) {
  Frame f;
  f.K = {W, H, 100.0, 100.0, W / 2.0 - 0.5, H / 2.0 - 0.5};
  f.depth.assign(static_cast<size_t>(W) * H, 1.0f);
  return f;
}
void put(Frame& f, int u, int v, float z) { f.depth[static_cast<size_t>(v) * f.K.width + u] = z; }
PointType at(const std::vector<PointType>& t, const Frame& f, int u, int v) {
  return t[static_cast<size_t>(v) * f.K.width + u];
}

}  // namespace

TEST(PointTypes, BoxOnAPlaneHasSurfaceEdgesAndCorners) {
  Frame f = background();
  for (int v = 5; v <= 12; ++v)
    for (int u = 4; u <= 14; ++u) put(f, u, v, 0.8f);  // a box top 0.2 m above the plane
  const auto t = classify_points(f);
  EXPECT_EQ(at(t, f, 9, 8), PointType::Surface);
  EXPECT_EQ(at(t, f, 4, 8), PointType::LeftEdge);
  EXPECT_EQ(at(t, f, 14, 8), PointType::RightEdge);
  EXPECT_EQ(at(t, f, 9, 5), PointType::UpEdge);
  EXPECT_EQ(at(t, f, 9, 12), PointType::DownEdge);
  EXPECT_EQ(at(t, f, 4, 5), PointType::LeftUpCorner);
  EXPECT_EQ(at(t, f, 4, 12), PointType::LeftDownCorner);
  EXPECT_EQ(at(t, f, 14, 5), PointType::RightUpCorner);
  EXPECT_EQ(at(t, f, 14, 12), PointType::RightDownCorner);
  // The plane around the box is nearer-bounded only: its neighbours on the box are closer, so
  // it stays a surface (only deeper neighbours open a direction).
  EXPECT_EQ(at(t, f, 3, 8), PointType::Surface);
  EXPECT_EQ(at(t, f, 0, 0), PointType::Surface);  // image border never opens a direction
}

TEST(PointTypes, ThinRodsAreSpinesAndTheirEndsAreTips) {
  Frame f = background();
  for (int v = 3; v <= 15; ++v) put(f, 6, v, 0.7f);   // a vertical rod one pixel wide
  for (int u = 9; u <= 17; ++u) put(f, u, 10, 0.7f);  // a horizontal rod one pixel high
  const auto t = classify_points(f);
  EXPECT_EQ(at(t, f, 6, 9), PointType::VerticalSpine);
  EXPECT_EQ(at(t, f, 6, 3), PointType::UpTip);
  EXPECT_EQ(at(t, f, 6, 15), PointType::DownTip);
  EXPECT_EQ(at(t, f, 13, 10), PointType::HorizontalSpine);
  EXPECT_EQ(at(t, f, 9, 10), PointType::LeftTip);
  EXPECT_EQ(at(t, f, 17, 10), PointType::RightTip);
}

TEST(PointTypes, AnIsolatedPixelIsNoise) {
  Frame f = background();
  put(f, 10, 10, 0.5f);
  const auto t = classify_points(f);
  EXPECT_EQ(at(t, f, 10, 10), PointType::Noise);
}

TEST(PointTypes, AllSixteenTypesAppearAndTheThresholdMatters) {
  Frame f = background(40, 40);
  for (int v = 5; v <= 12; ++v)
    for (int u = 4; u <= 14; ++u) put(f, u, v, 0.8f);
  for (int v = 20; v <= 32; ++v) put(f, 6, v, 0.7f);
  for (int u = 20; u <= 30; ++u) put(f, u, 25, 0.7f);
  put(f, 35, 35, 0.5f);
  std::map<PointType, int> seen;
  for (auto p : classify_points(f)) ++seen[p];
  for (int bits = 0; bits < 16; ++bits)
    EXPECT_GT(seen[static_cast<PointType>(bits)], 0) << name(static_cast<PointType>(bits));
  // The box's 0.2 m step is below a threshold of 0.25 m: its rim becomes surface.
  const auto t = classify_points(f, 0.25);
  for (int v = 5; v <= 12; ++v)
    for (int u = 4; u <= 14; ++u) EXPECT_EQ(at(t, f, u, v), PointType::Surface) << u << "," << v;
  EXPECT_EQ(at(t, f, 6, 25), PointType::VerticalSpine);  // the rods' 0.3 m step still counts
}

TEST(PointTypes, InvalidNeighboursWithoutAValidPixelBeyondNeverOpenADirection) {
  Frame f = background();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  put(f, 10, 10, 0.8f);
  put(f, 9, 10, nan);
  put(f, 11, 10, nan);
  put(f, 10, 9, nan);
  put(f, 10, 11, 0.8f);
  const auto t = classify_points(f, kDefaultDepthThreshold, 0);  // no gap skipping
  EXPECT_EQ(at(t, f, 10, 10), PointType::Surface);
  EXPECT_EQ(at(t, f, 9, 10), PointType::Invalid);
  // Its left, right and lower neighbours are the deeper plane; the upper one is the same surface.
  EXPECT_EQ(at(t, f, 10, 11), PointType::DownTip);
}

TEST(PointTypes, SilhouetteDropoutIsSkippedUpToMaxGap) {
  // A box edge at u = 10 whose two outer pixels were dropped, as the D435 drops silhouettes.
  Frame f = background();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int v = 0; v < 20; ++v) {
    for (int u = 10; u < 20; ++u) put(f, u, v, 0.8f);
    put(f, 8, v, nan);
    put(f, 9, v, nan);
  }
  EXPECT_EQ(at(classify_points(f, kDefaultDepthThreshold, 3), f, 10, 5), PointType::LeftEdge);
  EXPECT_EQ(at(classify_points(f, kDefaultDepthThreshold, 2), f, 10, 5), PointType::LeftEdge);
  EXPECT_EQ(at(classify_points(f, kDefaultDepthThreshold, 1), f, 10, 5), PointType::Surface);
}
