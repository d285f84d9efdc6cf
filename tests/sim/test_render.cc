// Rendered depth (EGL) against mj_ray, segmentation against the geoms the rays hit, and the
// observation's determinism.
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <cmath>
#include <cstring>

#include "vgrasp/core/cloud.h"
#include "vgrasp/sim/depth_camera.h"
#include "vgrasp/sim/egl_context.h"
#include "vgrasp/sim/sim_backend.h"

using namespace vgrasp;
using namespace vgrasp::sim;
using namespace vgrasp::world_model;

namespace {
const std::string kScenes = std::string(VGRASP_SOURCE_DIR) + "/scenes/";

// A pixel is an edge pixel if its 5x5 neighbourhood (by mj_ray) hits another geom object id or
// spans more than 1 cm of depth, or if anything in it was missed.
bool interior(const Frame& ray, int u, int v) {
  const int W = ray.K.width, H = ray.K.height;
  if (u < 2 || v < 2 || u >= W - 2 || v >= H - 2) return false;
  const float z0 = ray.at(u, v);
  const int id0 = ray.object_id[v * W + u];
  if (!std::isfinite(z0)) return false;
  for (int dv = -2; dv <= 2; ++dv)
    for (int du = -2; du <= 2; ++du) {
      const float z = ray.at(u + du, v + dv);
      if (!std::isfinite(z) || std::fabs(z - z0) > 0.01f ||
          ray.object_id[(v + dv) * W + u + du] != id0)
        return false;
    }
  return true;
}

class Render : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    cfg_ = new SceneConfig(load_scene(kScenes + "pillars.yaml"));
    pool_ = new ObjectPool(load_pool(cfg_->pool_file));
    world_ = new World(*cfg_, *pool_, 8);
    egl_ = new EglContext();
    renderer_ = new DepthRenderer(*world_, *egl_);
  }
  static void TearDownTestSuite() {
    delete renderer_;
    delete egl_;
    delete world_;
    delete pool_;
    delete cfg_;
  }
  static SceneConfig* cfg_;
  static ObjectPool* pool_;
  static World* world_;
  static EglContext* egl_;
  static DepthRenderer* renderer_;
};
SceneConfig* Render::cfg_;
ObjectPool* Render::pool_;
World* Render::world_;
EglContext* Render::egl_;
DepthRenderer* Render::renderer_;

}  // namespace

TEST_F(Render, DepthAgreesWithMjRayOnNonEdgePixels) {
  for (const auto& cam : cfg_->cameras) {
    const Frame gl = renderer_->render(cam, false);
    const Frame ray = raycast_depth(*world_, cam, 2);
    EXPECT_TRUE(gl.T_world_cam.isApprox(ray.T_world_cam));
    size_t n = 0, bad = 0;
    double worst = 0;
    for (int v = 0; v < gl.K.height; ++v)
      for (int u = 0; u < gl.K.width; ++u) {
        if (!interior(ray, u, v)) continue;
        ++n;
        const double e = std::fabs(gl.at(u, v) - ray.at(u, v));
        worst = std::max(worst, std::isfinite(e) ? e : 1.0);
        bad += !(e < 0.001);
      }
    EXPECT_GT(n, 200000u) << cam.name;
    EXPECT_EQ(bad, 0u) << cam.name << ": worst " << worst * 1000 << " mm over " << n << " px";
  }
}

TEST_F(Render, SegmentationIdsMatchTheObjectsTheRaysHit) {
  const auto& cam = cfg_->cameras[0];
  const Frame gl = renderer_->render(cam, true);
  const Frame ray = raycast_depth(*world_, cam, 2);
  size_t n = 0, agree = 0, object_px = 0;
  for (int v = 0; v < gl.K.height; ++v)
    for (int u = 0; u < gl.K.width; ++u) {
      if (!interior(ray, u, v)) continue;
      ++n;
      const int id = ray.object_id[v * gl.K.width + u];
      agree += gl.object_id[v * gl.K.width + u] == id;
      object_px += id > 0;
    }
  EXPECT_GT(object_px, 1000u);  // the objects are in view
  EXPECT_EQ(agree, n);
  // Every placed object that the rays see appears in the segmentation too.
  for (const auto& o : world_->objects()) {
    size_t seen_ray = 0, seen_gl = 0;
    for (size_t i = 0; i < ray.object_id.size(); ++i) {
      seen_ray += ray.object_id[i] == o.id;
      seen_gl += gl.object_id[i] == o.id;
    }
    if (seen_ray > 20)
      EXPECT_NEAR(double(seen_gl), double(seen_ray), 0.1 * seen_ray + 10) << o.name;
  }
}

TEST_F(Render, IntrinsicsAndPoseMatchTheRigOfFigure13) {
  const Frame f = renderer_->render(cfg_->cameras[0], false);
  // camera 1: azimuth +60°, 0.6 m from O_f, 0.6 m high, looking at O_f.
  EXPECT_TRUE(f.T_world_cam.translation().isApprox(
      Eigen::Vector3d(0.3, 0.6 * std::sin(M_PI / 3), 0.6), 1e-6));
  const Eigen::Vector3d z = f.T_world_cam.linear().col(2);
  EXPECT_TRUE(z.isApprox(-f.T_world_cam.translation().normalized(), 1e-6));
  EXPECT_NEAR(f.K.fx, 240.0 / std::tan(29.0 * M_PI / 180.0), 1e-6);
  EXPECT_EQ(f.K.width, 848);
  // The centre pixel's depth, cast through mj_ray independently, equals the rendered one.
  const Eigen::Vector3d o = f.T_world_cam.translation();
  const Eigen::Vector3d w =
      f.T_world_cam.linear() * Eigen::Vector3d((423 - f.K.cx) / f.K.fx, (239 - f.K.cy) / f.K.fy, 1);
  const mjtByte groups[6] = {1, 1, 1, 0, 0, 0};
  int geom = -1;
  const double z_ray =
      mj_ray(world_->model(), world_->data(), o.data(), w.data(), groups, 1, -1, &geom);
  EXPECT_NEAR(f.at(423, 239), z_ray, 0.001);
}

TEST_F(Render, ObservationsAreDeterministicPerSeed) {
  SimBackend a(*world_, *egl_), b(*world_, *egl_);
  const auto oa = a.observe(), ob = b.observe();
  ASSERT_EQ(oa.frames.size(), 2u);
  for (size_t i = 0; i < 2; ++i)
    EXPECT_EQ(0, std::memcmp(oa.frames[i].depth.data(), ob.frames[i].depth.data(),
                             oa.frames[i].depth.size() * sizeof(float)));
  // A second observation draws new noise (paper step VIII perceives again).
  const auto oa2 = a.observe();
  EXPECT_NE(0, std::memcmp(oa.frames[0].depth.data(), oa2.frames[0].depth.data(),
                           oa.frames[0].depth.size() * sizeof(float)));
  // The cloud of the table far from the objects lies on z = 0 within the noise.
  const Cloud c = frames_to_cloud({oa.frames[0]}, Workspace{{-0.6, 0.25, -0.1}, {-0.3, 0.6, 0.1}});
  ASSERT_GT(c.size(), 1000u);
  double mean = 0;
  for (const auto& p : c.points) mean += p.z();
  EXPECT_NEAR(mean / c.size(), 0.0, 0.001);
}

TEST(RenderSeeds, SameSeedGivesIdenticalDepthImagesAcrossWorldBuilds) {
  const SceneConfig cfg = load_scene(kScenes + "steps.yaml");
  const ObjectPool pool = load_pool(cfg.pool_file);
  EglContext egl;
  auto depth_of = [&](uint64_t seed) {
    World w(cfg, pool, seed);
    SimBackend b(w, egl);
    return b.observe().frames;  // noisy frames, as a detector sees them
  };
  const auto a = depth_of(31), b = depth_of(31), c = depth_of(32);
  ASSERT_EQ(a.size(), 2u);
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(0,
              std::memcmp(a[i].depth.data(), b[i].depth.data(), a[i].depth.size() * sizeof(float)));
    EXPECT_EQ(a[i].object_id, b[i].object_id);
    EXPECT_NE(0,
              std::memcmp(a[i].depth.data(), c[i].depth.data(), a[i].depth.size() * sizeof(float)));
  }
}
