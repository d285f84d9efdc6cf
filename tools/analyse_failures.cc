// Which executed grasps had the background between the fingers? Reads an experiment's trial log,
// rebuilds each round's background from its seed (blocks are generated from the seed and never
// move), and tests the closing region of every attempted grasp (hand frame: x in [0, depth],
// y within the open aperture, z within the finger height; gripper.h) against the background
// blocks. Prints per stage the attempts, and the failures and successes whose closing region is
// at least 5 % inside a block — grasps of a pillar or a step edge, which the arm can close on but
// never remove ("closed on nothing" in the outcome's terms: no object between the fingers).
//
// usage: vgrasp_analyse_failures RESULTS_DIR   (e.g. results/table2)
#include <mujoco/mujoco.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "vgrasp/core/error.h"
#include "vgrasp/core/gripper.h"
#include "vgrasp/sim/sim_round.h"
#include "vgrasp/sim/world.h"
#include "vgrasp/world_model/object_pool.h"
#include "vgrasp/world_model/scene_config.h"

namespace fs = std::filesystem;
using nlohmann::json;
using namespace vgrasp;

namespace {

struct Box {
  Eigen::Vector3d c, h;
};

std::vector<Box> background_blocks(const std::string& background, uint64_t seed) {
  const std::string scenes = (fs::path(VGRASP_SOURCE_DIR) / "scenes").string();
  const world_model::SceneConfig cfg = world_model::load_scene(sim::scene_file(scenes, background));
  const world_model::ObjectPool pool = world_model::load_pool(cfg.pool_file);
  sim::WorldOptions wo;
  wo.num_objects = 0;
  wo.settle = false;
  const sim::World w(cfg, pool, seed, wo);
  const mjModel* m = w.model();
  std::vector<Box> out;
  for (int g = 0; g < m->ngeom; ++g) {
    const char* n = mj_id2name(m, mjOBJ_GEOM, g);
    if (!n || std::string(n).rfind("block_", 0) != 0) continue;
    out.push_back(
        {Eigen::Vector3d(m->geom_pos[3 * g], m->geom_pos[3 * g + 1], m->geom_pos[3 * g + 2]),
         Eigen::Vector3d(m->geom_size[3 * g], m->geom_size[3 * g + 1], m->geom_size[3 * g + 2])});
  }
  return out;
}

Eigen::Vector3d vec(const json& j) {
  return {j[0].get<double>(), j[1].get<double>(), j[2].get<double>()};
}

// Share of the closing region's sample points inside a block (2 mm margin).
double background_share(const json& grasp, const std::vector<Box>& blocks,
                        const GripperGeometry& g) {
  const Eigen::Vector3d p = vec(grasp.at("position")), a = vec(grasp.at("approach")),
                        c = vec(grasp.at("closing"));
  const Eigen::Vector3d b = a.cross(c);
  int in = 0, n = 0;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 9; ++j)
      for (int k = 0; k < 3; ++k) {
        const Eigen::Vector3d q = p + a * (g.depth * (i + 0.5) / 6) +
                                  c * (g.max_aperture * ((j + 0.5) / 9 - 0.5)) +
                                  b * (g.height * ((k + 0.5) / 3 - 0.5));
        ++n;
        for (const auto& bx : blocks)
          if (((q - bx.c).cwiseAbs() - bx.h).maxCoeff() < 0.002) {
            ++in;
            break;
          }
      }
  return double(in) / n;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: vgrasp_analyse_failures RESULTS_DIR\n");
    return 2;
  }
  try {
    const std::string path = (fs::path(argv[1]) / "trials.jsonl").string();
    std::ifstream in(path);
    if (!in) throw Error(path + ": cannot read the trial log");
    struct Row {
      int attempts = 0, failures = 0, failures_bg = 0, successes_bg = 0;
      std::map<std::string, std::pair<int, int>> by_outcome;  // outcome -> (all, background)
    };
    std::map<std::string, Row> rows;
    std::vector<std::string> order;
    std::map<std::string, uint64_t> seed_of;  // stage id + round -> seed
    std::map<std::pair<std::string, uint64_t>, std::vector<Box>> cache;
    const GripperGeometry g;
    std::string line;
    int ln = 0;
    while (std::getline(in, line)) {
      ++ln;
      if (line.empty()) continue;
      const json j = json::parse(line);
      const json& s = j.at("stage");
      const std::string bg = s.at("background");
      const std::string id = bg + "-" + std::to_string(s.at("cameras").get<int>()) + "cam-" +
                             s.at("detector").get<std::string>();
      const std::string key = id + "#" + std::to_string(j.at("round").get<int>());
      if (j.at("event") == "round") {
        seed_of[key] = j.at("seed").get<uint64_t>();
        if (!rows.count(id)) order.push_back(id);
        rows[id];
        continue;
      }
      if (j.at("event") != "attempt") continue;
      const uint64_t seed = seed_of.at(key);
      auto& blocks = cache[{bg, seed}];
      if (blocks.empty()) blocks = background_blocks(bg, seed);
      const bool on_bg = background_share(j.at("grasp"), blocks, g) >= 0.05;
      Row& r = rows[id];
      ++r.attempts;
      const bool ok = j.at("success").get<bool>();
      r.failures += !ok;
      r.failures_bg += !ok && on_bg;
      r.successes_bg += ok && on_bg;
      auto& o = r.by_outcome[j.at("outcome").get<std::string>()];
      ++o.first;
      o.second += on_bg;
    }
    std::printf(
        "| stage | attempts | failures | failures with background in the hand | successes with "
        "background in the hand | by outcome (all / background in hand) "
        "|\n|---|---|---|---|---|---|\n");
    for (const auto& id : order) {
      const Row& r = rows[id];
      std::string oc;
      for (const auto& [k, v] : r.by_outcome)
        if (k != "success")
          oc += (oc.empty() ? "" : ", ") + k + " " + std::to_string(v.first) + " / " +
                std::to_string(v.second);
      std::printf("| %s | %d | %d | %d (%.0f %%) | %d | %s |\n", id.c_str(), r.attempts, r.failures,
                  r.failures_bg, r.failures ? 100.0 * r.failures_bg / r.failures : 0.0,
                  r.successes_bg, oc.c_str());
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "vgrasp_analyse_failures: %s\n", e.what());
    return 1;
  }
  return 0;
}
