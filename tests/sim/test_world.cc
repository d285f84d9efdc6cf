// Scenes from seeds: determinism, settling at rest inside the field, no interpenetration, and
// user-supplied objects (mesh through assimp, MJCF).
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <filesystem>
#include <fstream>

#include "../test_support.h"
#include "vgrasp/sim/world.h"

using namespace vgrasp::sim;
using namespace vgrasp::world_model;
namespace fs = std::filesystem;

namespace {
const std::string kScenes = std::string(VGRASP_SOURCE_DIR) + "/scenes/";

std::vector<double> object_qpos(const World& w) {
  std::vector<double> q;
  for (const auto& o : w.objects())
    for (int k = 0; k < 7; ++k) q.push_back(w.data()->qpos[o.qpos_adr + k]);
  return q;
}
}  // namespace

TEST(World, SameSeedSameObjectsAndPosesOtherSeedDiffers) {
  const SceneConfig cfg = load_scene(kScenes + "steps.yaml");
  const ObjectPool pool = load_pool(cfg.pool_file);
  World a(cfg, pool, 21), b(cfg, pool, 21), c(cfg, pool, 22);
  ASSERT_EQ(a.objects().size(), 10u);
  std::vector<std::string> na, nc;
  for (size_t i = 0; i < 10; ++i) {
    EXPECT_EQ(a.objects()[i].name, b.objects()[i].name);
    na.push_back(a.objects()[i].name);
    nc.push_back(c.objects()[i].name);
  }
  EXPECT_EQ(object_qpos(a), object_qpos(b));  // bitwise: same doubles
  EXPECT_NE(na, nc);
  EXPECT_NE(object_qpos(a), object_qpos(c));
  // The background is drawn from the seed too.
  EXPECT_EQ(a.mjcf(), b.mjcf());
  EXPECT_NE(a.mjcf(), c.mjcf());
}

class Settling : public ::testing::TestWithParam<std::tuple<std::string, int>> {};

TEST_P(Settling, EveryObjectRestsInsideTheFieldWithoutInterpenetration) {
  const auto [scene, seed] = GetParam();
  const SceneConfig cfg = load_scene(kScenes + scene + ".yaml");
  const ObjectPool pool = load_pool(cfg.pool_file);
  World w(cfg, pool, static_cast<uint64_t>(seed));
  ASSERT_EQ(w.objects().size(), 10u);
  const auto before = object_qpos(w);
  // Independent check of "at rest": half a second more physics moves nothing by > 2 mm.
  for (int i = 0; i < 250; ++i) mj_step(w.model(), w.data());
  mj_forward(w.model(), w.data());
  const auto after = object_qpos(w);
  for (size_t i = 0; i < w.objects().size(); ++i) {
    const auto& o = w.objects()[i];
    const Eigen::Vector3d p0(&before[7 * i]), p1(&after[7 * i]);
    EXPECT_LT((p1 - p0).norm(), 0.002) << o.name;
    EXPECT_LE(std::abs(p1.x()), cfg.field.x() / 2) << o.name;
    EXPECT_LE(std::abs(p1.y()), cfg.field.y() / 2) << o.name;
    EXPECT_GT(p1.z(), 0.0) << o.name;
  }
  // Penetration between objects, from MuJoCo's own contact distances.
  const mjData* d = w.data();
  for (int i = 0; i < d->ncon; ++i) {
    const int a = w.object_of_geom(d->contact[i].geom1), b = w.object_of_geom(d->contact[i].geom2);
    if (a > 0 && b > 0 && a != b)
      EXPECT_GT(d->contact[i].dist, -0.002) << "objects " << a << ", " << b;
  }
  EXPECT_LT(w.max_object_penetration(), 0.002);
}

INSTANTIATE_TEST_SUITE_P(Backgrounds, Settling,
                         ::testing::Combine(::testing::Values("steps", "pillars", "tabletop"),
                                            ::testing::Values(3, 4)));

TEST(World, BackgroundsDifferAsFigure12Says) {
  const ObjectPool pool = load_pool(std::string(VGRASP_SOURCE_DIR) + "/models/objects/pool.yaml");
  WorldOptions empty;
  empty.num_objects = 0;
  const World table(load_scene(kScenes + "tabletop.yaml"), pool, 5, empty);
  const World steps(load_scene(kScenes + "steps.yaml"), pool, 5, empty);
  const World pillars(load_scene(kScenes + "pillars.yaml"), pool, 5, empty);
  EXPECT_EQ(table.background_top(), 0.0);
  // Steps: stacks of 25 mm planks, so every top is a multiple of the plank thickness.
  const double t = steps.background_top();
  EXPECT_GT(t, 0.0);
  EXPECT_NEAR(std::fmod(t + 1e-9, 0.025), 0.0, 1e-6);
  EXPECT_GE(pillars.background_top(), 0.04);
  EXPECT_LE(pillars.background_top(), 0.12);
}

TEST(World, UserMeshAndMjcfObjectsJoinARound) {
  const fs::path dir = vgrasp::test::temp_dir() / "vgrasp_test_user_objects";
  fs::create_directories(dir);
  // A 40 x 30 x 20 mm box as an OBJ, in millimetres (scale 0.001).
  std::ofstream(dir / "brick.obj") << "v -20 -15 -10\nv 20 -15 -10\nv 20 15 -10\nv -20 15 -10\n"
                                      "v -20 -15 10\nv 20 -15 10\nv 20 15 10\nv -20 15 10\n"
                                      "f 1 3 2\nf 1 4 3\nf 5 6 7\nf 5 7 8\nf 1 2 6\nf 1 6 5\n"
                                      "f 2 3 7\nf 2 7 6\nf 3 4 8\nf 3 8 7\nf 4 1 5\nf 4 5 8\n";
  std::ofstream(dir / "puck.xml") << "<mujoco><worldbody><body name=\"puck\"><freejoint/>"
                                     "<geom type=\"cylinder\" size=\"0.02 0.01\" mass=\"0.02\"/>"
                                     "</body></worldbody></mujoco>\n";
  std::ofstream(dir / "pool.yaml")
      << "objects:\n"
         "  - {name: brick, mass: 0.03, mesh: brick.obj, scale: 0.001}\n"
         "  - {name: puck, mass: 0.02, mjcf: puck.xml}\n";
  const ObjectPool pool = load_pool((dir / "pool.yaml").string());
  ASSERT_EQ(pool.objects.size(), 2u);
  EXPECT_NEAR(pool.objects[0].bounding_radius(),
              std::sqrt(0.02 * 0.02 + 0.015 * 0.015 + 0.01 * 0.01), 1e-6);
  SceneConfig cfg = load_scene(kScenes + "tabletop.yaml");
  cfg.objects_per_round = 2;
  World w(cfg, pool, 1);
  ASSERT_EQ(w.objects().size(), 2u);
  const auto& brick = w.objects()[0].name == "brick" ? w.objects()[0] : w.objects()[1];
  ASSERT_EQ(brick.name, "brick");
  EXPECT_NEAR(w.model()->body_mass[brick.body], 0.03, 1e-9);
  for (const auto& o : w.objects()) EXPECT_TRUE(w.object_in_field(o)) << o.name;
  // The brick lies on one of its faces: its centre is 10, 15 or 20 mm above the table.
  const double z = w.object_pose(brick).translation().z();
  EXPECT_TRUE(std::abs(z - 0.010) < 0.002 || std::abs(z - 0.015) < 0.002 ||
              std::abs(z - 0.020) < 0.002)
      << z;
}

TEST(World, PoolHasThirtyFourLightObjects) {
  const ObjectPool pool = load_pool(std::string(VGRASP_SOURCE_DIR) + "/models/objects/pool.yaml");
  ASSERT_EQ(pool.objects.size(), 34u);  // paper §4.2
  for (const auto& o : pool.objects) {
    EXPECT_LE(o.mass, 0.050) << o.name;  // paper §4.1: "light-weight objects (up to 50 g)"
    EXPECT_FALSE(o.parts.empty()) << o.name;
  }
}
