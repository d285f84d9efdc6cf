// The background model (core/background.h): the empty field's cells, and step IV skipping samples
// on them. Geometry by hand: a camera 1 m above the origin looking down at a table plane z = 0.
#include <gtest/gtest.h>

#include "vgrasp/core/background.h"

using namespace vgrasp;

namespace {

Frame down_frame(float depth) {
  Frame f;
  f.camera = "down";
  f.K = {400, 300, 500.0, 500.0, 199.5, 149.5};  // ~2 mm between points at 1 m: denser than
                                                 // the 3 mm cells
  f.T_world_cam.linear() << 1, 0, 0, 0, -1, 0, 0, 0, -1;
  f.T_world_cam.translation() = Eigen::Vector3d(0, 0, 1.0);
  f.depth.assign(400 * 300, depth);
  return f;
}

}  // namespace

TEST(Background, PointsOnTheEmptyFieldAreNearAndPointsAboveItAreNot) {
  const Frame table = down_frame(0.98f);  // a block top 2 cm above the table fills the view
  const BackgroundModel bg({table}, Workspace{});
  EXPECT_GT(bg.cells(), 100u);
  // Directly under the camera the empty field's surface is at z = 0.02.
  EXPECT_TRUE(bg.near({0.0f, 0.0f, 0.02f}));
  EXPECT_TRUE(bg.near({0.1f, -0.05f, 0.021f}));
  // An object 1 cm above that surface is not background; nor is anything outside the view.
  EXPECT_FALSE(bg.near({0.0f, 0.0f, 0.03f}));
  EXPECT_FALSE(bg.near({0.0f, 0.0f, 0.10f}));
  EXPECT_FALSE(bg.near({2.0f, 2.0f, 0.02f}));  // the view spans +-0.39 m x +-0.29 m
}

TEST(Background, TheWorkspaceCropsTheModel) {
  const Frame table = down_frame(0.98f);
  Workspace ws;
  ws.min = {0.0, -1.0, -1.0};  // only x >= 0
  const BackgroundModel bg({table}, ws);
  EXPECT_TRUE(bg.near({0.1f, 0.0f, 0.02f}));
  EXPECT_FALSE(bg.near({-0.1f, 0.0f, 0.02f}));
}
