// The vgrasp command line. `vgrasp render` builds a scene from a seed, renders every camera of the
// rig and writes per camera: 16-bit depth PNG (mm), false-colour depth, segmentation, a world-frame
// PCD and the camera JSON, plus an RGB overview; then prints a one-screen summary.
#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "vgrasp/bench/experiment.h"
#include "vgrasp/hardware/calibration.h"
#ifdef VGRASP_HAVE_ROS
#include "vgrasp/hardware/hardware_backend.h"
#endif
#include "vgrasp/core/atomic_file.h"
#include "vgrasp/core/classifier.h"
#include "vgrasp/core/cloud.h"
#include "vgrasp/core/completeness.h"
#include "vgrasp/core/error.h"
#include "vgrasp/core/frame_io.h"
#include "vgrasp/core/pcd_io.h"
#include "vgrasp/core/perception.h"
#include "vgrasp/core/pictures.h"
#include "vgrasp/core/random.h"
#include "vgrasp/sim/depth_camera.h"
#include "vgrasp/sim/egl_context.h"
#include "vgrasp/sim/object_pool.h"
#include "vgrasp/sim/scene_config.h"
#include "vgrasp/sim/sim_backend.h"
#include "vgrasp/sim/sim_round.h"
#include "vgrasp/sim/training_data.h"
#include "vgrasp/sim/world.h"

namespace fs = std::filesystem;
using namespace vgrasp;

namespace {

const char* kUsage = R"(usage: vgrasp <command> [options]

commands:
  experiment  the paper's clearing experiments (§4.2-4.3): stages of background x cameras x
              detector, rounds of trials executed by the simulated arm; writes the trial log and
              Table 2 (Markdown, CSV) and prints the table
  calibrate  T_world_cam of a camera from one image of a ChArUco board on the field (OpenCV)
  board      draw the calibration board as a PNG to print (or to texture a simulated one)
  render   build a scene from a seed, render its cameras, write images, clouds and camera JSON
  table2             Table 2 recomputed from an experiment folder's logs (--out DIR)
  training-data      grasp images and labels from simulation for the classifier (HDF5)
  perception-report  the per-setting table of steps I-V (completeness, filters, survivors)
  perceive build a scene, observe it and run steps I-V (v-cloud, map, candidates, filters);
           print completeness and candidate counts, write the map and Fig. 4/9/10-style pictures
  scenes   list the scene files shipped in scenes/

render options:
  --scene NAME|FILE   steps, pillars, tabletop or a scene YAML            (default steps)
  --seed N            round seed; seeds >= 1000 are kept for evaluation  (default 1)
  --cameras N         use the first N cameras of the rig (1 or 2)         (default all)
  --out DIR           output folder                                       (default out/render)
  --no-noise          ideal depth (no D435 noise model)
  --objects a,b,c     place these pool objects instead of a random draw
  --dump-mjcf FILE    also write the composed MuJoCo model

perceive options: --scene, --seed, --cameras, --out, --no-noise as above, and
  --candidates N      N of step IV: hand poses evaluated = samples x 8 orientations, as the
                      paper's §4.1/§4.6 count it (core/candidates.h)       (default 2000)
  --reference         no v-cloud filters (the reference method's candidate set)
  --completeness-height H  top of the field volume for eq. 3 (m)            (default 0.1)

experiment options (lists are comma-separated):
  --backgrounds L     steps,pillars,tabletop                               (default steps)
  --cameras L         1,2                                                  (default 1)
  --detectors L       vcloud,gpd,gpd-heuristic                             (default vcloud,gpd)
  --rounds K          rounds per stage (paper: 10)                         (default 2)
  --trials T          trials per round (paper: 10)                         (default 10)
  --seed S            round k uses seed S+k; evaluation seeds are >= 1000  (default 1000)
  --protocol P        paper, thesis (until clear / 3 failures / 3 empty detections) or vgn
  --jobs J            worker processes over rounds (same log for any J)    (default 1)
  --weights a,b,c,d   eq. 2 weights: visibility, classifier, manipulability, arm config
                      (paper §3.3: 0.4,0.4,0.1,0.1; must sum to 1)
  --candidates N, --no-noise, --out DIR (default results/experiment), --model FILE.onnx
  --scorer S          step VI: onnx (the shipped LeNet), or an oracle from the ground truth:
                      oracle-geometric (GPD's antipodal test on the true shapes) or
                      oracle-physics (the free KG-2 on a copy of the round, labelling in the
                      detector's ranking until K pass); in every record  (default onnx)
  --oracle-k K        oracle-physics: positives to find per detection      (default 1)
  --diagnose          label every executed grasp with the free hand and GPD's geometric test on
                      the ground truth (logged as label_physics / label_geometric; ~0.5 s each)
  --skip-background   step IV does not sample on the background (the empty field seen by the
                      cameras): pillars and step edges fit the hand but cannot be removed. Not
                      the paper's method; logged in the round records (bench/TABLE2.md)
  --clearance         step IV also rejects hands whose approach from the pre-grasp pose (fingers,
                      palm, wrist) would hit a mapped point, or whose pads would close on the
                      background; samples off the background. Not the paper's method (GPD tests
                      the final pose only; core/hand_clearance.h); logged in the round records
  --full              the paper's 12 stages: all backgrounds x 1,2 cameras x vcloud,gpd, 10 rounds
  A killed run resumes: run the same command again (finished rounds are kept in DIR/rounds).
  --backend B         sim, or hardware: the real arm and cameras through ROS1 (hardware/README.md)
  --hardware-config F the hardware backend's YAML (driver, camera topics, calibration, limits)
  --assume-yes        answer the operator's questions with yes (dry runs against the stand-in
                      driver only: nobody confirms the first motion or judges the attempts)

calibrate: --image FILE --intrinsics fx,fy,cx,cy --board-pose x,y,z,roll,pitch,yaw (m, degrees:
  the board frame — lower-left corner of the printed image, x right, y up — in the world)
  [--board SXxSY,square,marker[,DICT]] (default 5x7,0.035,0.026,DICT_4X4_50) [--camera NAME]
  --out FILE.json
board: [--board SPEC] [--ppm PIXELS_PER_METRE (default 4000)] --out FILE.png

training-data: rounds of all backgrounds with 1 and 2 cameras -> grasp images + labels (HDF5)
  --rounds K --per-round M --out FILE.h5 [--seed S >= 100000] [--candidates N] [--geometric-only]
  [--skip-background] (no samples on the empty field's surface) [--dilate] (GPD-style image fill)
  [--clearance] (step IV's approach and closing-region tests, as the experiment's --clearance)
  [--label-v4] (the issue-4 physics label: no approach sweep, no carry, any held object)
  [--carry-time S] (s of the physics label's carry to the box; 0: lift only)  (default 1.5)
  --jobs J            worker processes over rounds (same file for any J)  (default 1)

perception-report: steps I-V on every background x 1 and 2 cameras; prints a Markdown table
  --rounds K          rounds (seeds --seed .. --seed+K-1) per setting       (default 5)
)";

struct Args {
  std::string cmd, scene = "steps", out = "out/render", dump;
  uint64_t seed = 1;
  int cameras = 0;
  bool noise = true, reference = false;
  int candidates = 2000, rounds = 5, per_round = 40, jobs = 1, oracle_k = 1;
  bool geometric_only = false, dilate = false, label_v4 = false;
  double carry_time = 1.5;
  double completeness_height = 0.1;
  std::vector<std::string> objects;
  std::vector<std::string> backgrounds{"steps"}, detectors{"vcloud", "gpd"};
  std::vector<int> camera_list{1};
  int trials = 10;
  bool rounds_set = false, full = false, diagnose = false;
  std::string protocol = "paper", model, weights, scorer = "onnx";
  std::string backend = "sim", hardware_config, image, intrinsics, board, board_pose,
              camera = "camera1";
  bool assume_yes = false, skip_background = false, clearance = false;
  double ppm = 4000;
};

std::vector<std::string> split(const std::string& v) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : v + ",") {
    if (c == ',') {
      if (!cur.empty()) out.push_back(cur);
      cur.clear();
    } else
      cur += c;
  }
  return out;
}

// A comma-separated list of numbers given to `option`; one error naming the option and the item.
std::vector<double> numbers(const std::string& option, const std::string& v) {
  std::vector<double> out;
  for (const auto& item : split(v)) {
    char* end = nullptr;
    const double x = std::strtod(item.c_str(), &end);
    if (*end || !std::isfinite(x))
      throw Error(option + ": '" + item + "' is not a number (in '" + v + "')");
    out.push_back(x);
  }
  return out;
}

std::string scene_path(const std::string& s) {
  if (fs::exists(s)) return s;
  const fs::path p = fs::path(VGRASP_SOURCE_DIR) / "scenes" / (s + ".yaml");
  if (fs::exists(p)) return p.string();
  throw Error("--scene: unknown scene '" + s +
              "' (expected steps, pillars, tabletop or a YAML file)");
}

Args parse(int argc, char** argv) {
  Args a;
  if (argc < 2) throw Error(std::string("missing command\n") + kUsage);
  a.cmd = argv[1];
  for (int i = 2; i < argc; ++i) {
    const std::string k = argv[i];
    auto val = [&]() -> std::string {
      if (i + 1 >= argc) throw Error(k + ": missing value");
      return argv[++i];
    };
    auto integer = [&](const std::string& v) -> long long {
      char* end = nullptr;
      const long long x = std::strtoll(v.c_str(), &end, 10);
      if (v.empty() || *end) throw Error(k + ": expected an integer, got '" + v + "'");
      return x;
    };
    if (k == "--scene")
      a.scene = val();
    else if (k == "--seed") {
      const long long s = integer(val());
      if (s < 0) throw Error("--seed: expected a non-negative integer");
      a.seed = static_cast<uint64_t>(s);
    } else if (k == "--cameras") {
      const std::string v = val();
      a.camera_list.clear();
      for (double n : numbers(k, v)) {
        if (n != 1 && n != 2) throw Error("--cameras: expected 1, 2 or 1,2, got '" + v + "'");
        a.camera_list.push_back(static_cast<int>(n));
      }
      if (a.camera_list.empty()) throw Error("--cameras: expected 1, 2 or 1,2");
      a.cameras = a.camera_list.front();
    } else if (k == "--out")
      a.out = val();
    else if (k == "--no-noise")
      a.noise = false;
    else if (k == "--reference")
      a.reference = true;
    else if (k == "--jobs") {
      a.jobs = static_cast<int>(integer(val()));
      if (a.jobs <= 0 || a.jobs > 64) throw Error("--jobs: expected 1..64");
    } else if (k == "--geometric-only")
      a.geometric_only = true;
    else if (k == "--per-round") {
      a.per_round = static_cast<int>(integer(val()));
      if (a.per_round <= 0 || a.per_round > 100000) throw Error("--per-round: expected 1..100000");
    } else if (k == "--samples") {
      throw Error(
          "--samples: replaced by --candidates N, N counted as the paper does: hand poses "
          "(samples x 8 orientations; --samples 250 is --candidates 2000)");
    } else if (k == "--candidates") {
      a.candidates = static_cast<int>(integer(val()));
      if (a.candidates < 8 || a.candidates > 1000000)
        throw Error("--candidates: expected hand poses in 8..1000000 (paper §4.1: 2000)");
    } else if (k == "--scorer") {
      a.scorer = val();
      check_scorer_name(a.scorer);
    } else if (k == "--oracle-k") {
      a.oracle_k = static_cast<int>(integer(val()));
      if (a.oracle_k <= 0 || a.oracle_k > 1000) throw Error("--oracle-k: expected 1..1000");
    } else if (k == "--rounds") {
      a.rounds_set = true;
      a.rounds = static_cast<int>(integer(val()));
      if (a.rounds <= 0 || a.rounds > 1000) throw Error("--rounds: expected 1..1000");
    } else if (k == "--completeness-height") {
      char* end = nullptr;
      const std::string v = val();
      a.completeness_height = std::strtod(v.c_str(), &end);
      if (v.empty() || *end || !(a.completeness_height > 0.01 && a.completeness_height < 1.0))
        throw Error("--completeness-height: expected metres in (0.01, 1), got '" + v + "'");
    } else if (k == "--backgrounds")
      a.backgrounds = split(val());
    else if (k == "--detectors")
      a.detectors = split(val());
    else if (k == "--protocol")
      a.protocol = val();
    else if (k == "--model")
      a.model = val();
    else if (k == "--weights")
      a.weights = val();
    else if (k == "--full")
      a.full = true;
    else if (k == "--backend") {
      a.backend = val();
      if (a.backend != "sim" && a.backend != "hardware")
        throw Error("--backend: expected sim or hardware, got '" + a.backend + "'");
    } else if (k == "--hardware-config")
      a.hardware_config = val();
    else if (k == "--assume-yes")
      a.assume_yes = true;
    else if (k == "--skip-background")
      a.skip_background = true;
    else if (k == "--clearance")
      a.clearance = true;
    else if (k == "--dilate")
      a.dilate = true;
    else if (k == "--label-v4")
      a.label_v4 = true;
    else if (k == "--carry-time") {
      a.carry_time = std::stod(val());
      if (!(a.carry_time >= 0 && a.carry_time <= 10))
        throw Error("--carry-time: expected seconds in [0, 10]");
    } else if (k == "--image")
      a.image = val();
    else if (k == "--intrinsics")
      a.intrinsics = val();
    else if (k == "--board")
      a.board = val();
    else if (k == "--board-pose")
      a.board_pose = val();
    else if (k == "--camera")
      a.camera = val();
    else if (k == "--ppm") {
      const auto v = numbers(k, val());
      if (v.size() != 1 || !(v[0] >= 500 && v[0] <= 20000))
        throw Error("--ppm: expected 500..20000");
      a.ppm = v[0];
    } else if (k == "--diagnose")
      a.diagnose = true;
    else if (k == "--trials") {
      a.trials = static_cast<int>(integer(val()));
      if (a.trials <= 0 || a.trials > 1000) throw Error("--trials: expected 1..1000");
    } else if (k == "--dump-mjcf")
      a.dump = val();
    else if (k == "--objects") {
      std::string v = val(), cur;
      for (char c : v + ",") {
        if (c == ',') {
          if (!cur.empty()) a.objects.push_back(cur);
          cur.clear();
        } else
          cur += c;
      }
    } else if (k == "-h" || k == "--help") {
      std::cout << kUsage;
      std::exit(0);
    } else
      throw Error("unknown option '" + k + "'\n" + kUsage);
  }
  return a;
}

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

int cmd_render(const Args& a) {
  using clock = std::chrono::steady_clock;
  auto t0 = clock::now();
  sim::SceneConfig cfg = sim::load_scene(scene_path(a.scene));
  if (a.cameras > 0) sim::use_cameras(cfg, a.cameras);
  const sim::ObjectPool pool = sim::load_pool(cfg.pool_file);
  sim::WorldOptions opt;
  opt.object_names = a.objects;
  opt.settle = false;
  sim::World world(cfg, pool, a.seed, opt);
  if (!a.dump.empty()) std::ofstream(a.dump) << world.mjcf();
  world.settle();
  const double t_world = ms_since(t0);

  t0 = clock::now();
  sim::EglContext egl;
  sim::SimBackend backend(world, egl);
  if (!a.noise) {
    sim::NoiseParams np = cfg.noise;
    np.enabled = false;
    backend.set_noise(np);
  }
  const double t_ctx = ms_since(t0);
  t0 = clock::now();
  bench::Observation obs = backend.observe();
  const double t_obs = ms_since(t0);

  fs::create_directories(a.out);
  std::printf("vgrasp render — scene '%s' (%s), seed %llu, %zu camera(s), noise %s\n",
              cfg.name.c_str(), cfg.file.c_str(), static_cast<unsigned long long>(a.seed),
              cfg.cameras.size(), a.noise && cfg.noise.enabled ? "D435 model" : "off");
  std::printf("renderer: %s\n", egl.renderer().c_str());
  const auto& sr = world.settle_report();
  std::printf(
      "world: %zu objects, background top %.3f m, settled in %.2f s simulated (%d re-drops), "
      "max object penetration %.2f mm, built in %.0f ms\n",
      world.objects().size(), world.background_top(), sr.sim_time, sr.redrops,
      1000 * world.max_object_penetration(), t_world);
  std::printf("  %-3s %-16s %8s %8s %8s\n", "id", "object", "x [m]", "y [m]", "z [m]");
  for (const auto& o : world.objects()) {
    const Eigen::Vector3d p = world.object_pose(o).translation();
    std::printf("  %-3d %-16s %8.3f %8.3f %8.3f\n", o.id, o.name.c_str(), p.x(), p.y(), p.z());
  }
  std::printf("cameras (EGL context %.0f ms, observation of all cameras %.1f ms):\n", t_ctx, t_obs);
  for (const auto& f : obs.frames) {
    const std::string base = (fs::path(a.out) / f.camera).string();
    write_depth_png_mm(base + "_depth.png", f);
    write_depth_colour_png(base + "_depth_colour.png", f, 0.4, 1.2);
    write_segmentation_png(base + "_segmentation.png", f, base + "_object_id.png");
    write_camera_json(base + "_camera.json", f);
    const Cloud c = frames_to_cloud({f});
    write_pcd(base + "_cloud.pcd", c);
    size_t obj_px = 0;
    for (int32_t id : f.object_id) obj_px += id > 0;
    const Eigen::Vector3d t = f.T_world_cam.translation();
    std::printf(
        "  %-8s %dx%d fx %.1f  at (%.3f, %.3f, %.3f)  valid %5.1f %%  object px %6zu  cloud %zu "
        "pts\n",
        f.camera.c_str(), f.K.width, f.K.height, f.K.fx, t.x(), t.y(), t.z(),
        100.0 * f.valid_count() / f.depth.size(), obj_px, c.size());
  }
  sim::RgbImage rgb = backend.renderer().render_rgb("overview", 848, 480);
  write_rgb_png((fs::path(a.out) / "overview.png").string(), rgb.width, rgb.height, rgb.rgb);
  for (const auto& c : cfg.cameras) {
    sim::RgbImage im = backend.renderer().render_rgb(c.name, c.width, c.height);
    write_rgb_png((fs::path(a.out) / (c.name + "_rgb.png")).string(), im.width, im.height, im.rgb);
  }
  std::printf(
      "wrote %s/{overview.png, <camera>_{depth,depth_colour,segmentation,object_id,rgb}.png, "
      "<camera>_cloud.pcd, <camera>_camera.json}\n",
      a.out.c_str());
  return 0;
}

// Paper eq. 3 for a scene: the same seed without objects gives the empty field (same background).
Completeness scene_completeness(const sim::SceneConfig& cfg, const sim::ObjectPool& pool,
                                uint64_t seed, const std::vector<Frame>& frames,
                                const sim::EglContext& egl, double height) {
  sim::WorldOptions empty_opt;
  empty_opt.num_objects = 0;
  sim::World empty(cfg, pool, seed, empty_opt);
  sim::SimBackend empty_backend(empty, egl);
  const bench::Observation obs_empty = empty_backend.observe();
  CompletenessGrid grid;
  grid.volume = Workspace{{-cfg.field.x() / 2, -cfg.field.y() / 2, 0.0},
                          {cfg.field.x() / 2, cfg.field.y() / 2, height}};
  return completeness(frames, obs_empty.frames, grid);
}

int cmd_report(const Args& a) {
  // Per setting (background x cameras): completeness, N, collision-free hands, removals per filter,
  // what reaches the classifier for both methods, as shares of N (paper §4.6).
  sim::EglContext egl;
  std::printf(
      "| background | cameras | completeness | N (poses) | collision-free = reference's "
      "classifier input | palm not in v-cloud | palm within 2r | finger not in v-cloud | V_g < 0.9 "
      "| proposed's classifier input | share of N: proposed | paper | share of N: reference | "
      "paper | steps I-V (ms) |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const char* name : {"steps", "pillars", "tabletop"})
    for (int cams : {1, 2}) {
      sim::SceneConfig cfg = sim::load_scene(scene_path(name));
      sim::use_cameras(cfg, cams);
      if (!a.noise) cfg.noise.enabled = false;
      const sim::ObjectPool pool = sim::load_pool(cfg.pool_file);
      double P = 0, np = 0, nc = 0, r1 = 0, r2 = 0, r3 = 0, r4 = 0, ns = 0, t = 0;
      for (int i = 0; i < a.rounds; ++i) {
        const uint64_t seed = a.seed + static_cast<uint64_t>(i);
        sim::World world(cfg, pool, seed);
        sim::SimBackend backend(world, egl);
        const auto obs = backend.observe();
        P += scene_completeness(cfg, pool, seed, obs.frames, egl, a.completeness_height).p;
        PerceptionParams pp;
        pp.candidates.num_candidates = a.candidates;
        Rng rng(seed, 7);
        const PerceptionResult res = perceive(obs.frames, pp, rng);
        const auto& r = res.report;
        np += r.poses;
        nc += r.candidates;
        r1 += r.filters.removed_palm_not_visible;
        r2 += r.filters.removed_palm_too_close;
        r3 += r.filters.removed_finger;
        r4 += r.filters.removed_visibility;
        ns += r.survivors;
        t += 1000 * r.seconds_total;
      }
      const double k = a.rounds;
      // Paper §4.6 gives the shares for the steps background only.
      const bool steps = std::string(name) == "steps";
      const char* paper_prop = !steps ? "–" : cams == 1 ? "6.6 %" : "7.4 %";
      const char* paper_ref = !steps ? "–" : cams == 1 ? "19.2 %" : "19.7 %";
      std::printf(
          "| %s | %d | %.1f %% | %.0f | %.0f | %.0f | %.0f | %.0f | %.0f | %.0f | %.1f %% | %s | "
          "%.1f %% | %s | %.0f |\n",
          name, cams, 100 * P / k, np / k, nc / k, r1 / k, r2 / k, r3 / k, r4 / k, ns / k,
          np > 0 ? 100 * ns / np : 0.0, paper_prop, np > 0 ? 100 * nc / np : 0.0, paper_ref, t / k);
      std::fflush(stdout);
    }
  return 0;
}

int cmd_perceive(const Args& a) {
  sim::SceneConfig cfg = sim::load_scene(scene_path(a.scene));
  if (a.cameras > 0) sim::use_cameras(cfg, a.cameras);
  if (!a.noise) cfg.noise.enabled = false;
  const sim::ObjectPool pool = sim::load_pool(cfg.pool_file);
  sim::WorldOptions opt;
  opt.object_names = a.objects;
  sim::World world(cfg, pool, a.seed, opt);
  sim::WorldOptions empty_opt;
  empty_opt.num_objects = 0;  // the same field without objects (same seed: same background)
  sim::World empty(cfg, pool, a.seed, empty_opt);
  sim::EglContext egl;
  sim::SimBackend backend(world, egl), empty_backend(empty, egl);
  const bench::Observation obs = backend.observe();
  const bench::Observation obs_empty = empty_backend.observe();
  CompletenessGrid grid;
  grid.volume = Workspace{{-cfg.field.x() / 2, -cfg.field.y() / 2, 0.0},
                          {cfg.field.x() / 2, cfg.field.y() / 2, 0.2}};
  const Completeness P = completeness(obs.frames, obs_empty.frames, grid);

  PerceptionParams pp;
  pp.candidates.num_candidates = a.candidates;
  pp.apply_visibility_filters = !a.reference;
  Rng rng(a.seed, 7);
  const PerceptionResult res = perceive(obs.frames, pp, rng);
  const auto& r = res.report;
  std::printf("vgrasp perceive — scene '%s', seed %llu, %zu camera(s), %s\n", cfg.name.c_str(),
              static_cast<unsigned long long>(a.seed), cfg.cameras.size(),
              a.reference ? "reference (no v-cloud filters)" : "v-cloud filters");
  std::printf("completeness P = N_object / N_scene = %zu / %zu = %.1f %%   (paper eq. 3)\n",
              P.n_object, P.n_scene, 100 * P.p);
  std::printf(
      "step I-III: %zu cloud points, %zu v-cloud points -> map %zu occupied / %zu free voxels  "
      "%.1f ms\n",
      r.cloud_points, r.vcloud_points, r.mapped_cloud, r.mapped_vcloud, 1000 * r.seconds_map);
  std::printf(
      "step IV:    N = %d hand poses (%d samples drawn, %d framed, x %d orientations) -> %d "
      "collision-free (%.1f %% of N)  %.1f ms (normals %.1f, hand search %.1f)\n",
      r.poses, r.candidate_stats.samples, r.candidate_stats.frames_estimated,
      pp.candidates.num_orientations, r.candidates, r.poses ? 100.0 * r.candidates / r.poses : 0.0,
      1000 * r.seconds_candidates, 1000 * r.candidate_stats.seconds_normals,
      1000 * r.candidate_stats.seconds_search);
  if (!a.reference) {
    const auto& f = r.filters;
    std::printf(
        "step V:     key points remove %d (palm not in v-cloud %d, palm within 2r %d, finger %d), "
        "V_g < %.2f removes %d  %.1f ms\n",
        f.removed_palm_not_visible + f.removed_palm_too_close + f.removed_finger,
        f.removed_palm_not_visible, f.removed_palm_too_close, f.removed_finger,
        pp.visibility.min_visibility, f.removed_visibility, 1000 * r.seconds_filters);
  }
  std::printf(
      "reach the classifier: %d of N = %d: %.1f %%   (paper §4.6, steps: proposed 6.6 / 7.4 %%, "
      "reference 19.2 / 19.7 %% with 1 / 2 cameras)\n",
      r.survivors, r.poses, 100 * r.survive_share());
  std::printf("total steps I-V: %.1f ms\n", 1000 * r.seconds_total);

  fs::create_directories(a.out);
  const fs::path out(a.out);
  res.map->write_bt((out / "map.bt").string());
  write_pcd((out / "mapped_cloud.pcd").string(), res.mapped_cloud);
  write_pcd((out / "mapped_vcloud.pcd").string(), res.map->mapped_vcloud());
  write_vcloud_picture((out / "fig4_vcloud.png").string(), *res.map);
  const auto& pick = !res.survivors.empty()   ? res.survivors.front()
                     : res.candidates.empty() ? GraspCandidate{}
                                              : res.candidates.front();
  if (!res.candidates.empty()) {
    write_keypoint_picture((out / "fig9_keypoints.png").string(), pick, *res.map, pp.gripper);
    write_grasp_images_picture((out / "fig10_grasp_images.png").string(),
                               grasp_images(pick, *res.map, pp.gripper));
    // Also a removed one, for contrast, if any.
    for (const auto& c : res.candidates)
      if (check_key_points(c, *res.map, pp.gripper) != KeyPointVerdict::Pass) {
        write_keypoint_picture((out / "fig9_keypoints_removed.png").string(), c, *res.map,
                               pp.gripper);
        write_grasp_images_picture((out / "fig10_grasp_images_removed.png").string(),
                                   grasp_images(c, *res.map, pp.gripper));
        break;
      }
  }
  std::printf(
      "wrote %s/{map.bt, mapped_cloud.pcd, mapped_vcloud.pcd, fig4_vcloud.png, "
      "fig9_keypoints*.png, "
      "fig10_grasp_images*.png}\n",
      a.out.c_str());
  return 0;
}

int cmd_training_data(const Args& a) {
  sim::TrainingDataParams p;
  for (const char* name : {"steps", "pillars", "tabletop"})
    p.scene_files.push_back(scene_path(name));
  p.first_seed = a.seed >= 100000 ? a.seed : 100000;
  p.rounds = a.rounds;
  p.candidates_per_round = a.per_round;
  p.candidates = a.candidates;
  p.physics = !a.geometric_only;
  p.jobs = a.jobs;
  p.skip_background = a.skip_background;
  if (a.clearance) {
    p.clearance.approach_sweep = p.physics_params.pregrasp;
    p.clearance.reject_background_closing = true;
  }
  p.image.dilate = a.dilate;
  p.physics_params.carry = a.carry_time > 0;
  p.physics_params.carry_time = a.carry_time;
  if (a.label_v4) {
    p.physics_params.open_ctrl = 0.0;
    p.physics_params.sweep_poses = 0;
    p.physics_params.push_tolerance = 0;
    p.physics_params.carry = false;
    p.physics_params.aimed_only = false;
    p.geometric_params.sweep_poses = 0;
  }
  const std::string out = a.out == "out/render" ? "out/training.h5" : a.out;
  fs::create_directories(fs::path(out).parent_path().empty() ? fs::path(".")
                                                             : fs::path(out).parent_path());
  const auto t0 = std::chrono::steady_clock::now();
  const sim::TrainingDataStats st = sim::generate_training_data(p, out);
  std::printf(
      "wrote %s: %d rounds, %d examples; physics labels %d positive (%.1f %%), geometric %d "
      "positive (%.1f %%); %.0f s\n",
      out.c_str(), st.rounds, st.examples, st.physics_positive,
      100.0 * st.physics_positive / std::max(1, st.examples), st.geometric_positive,
      100.0 * st.geometric_positive / std::max(1, st.examples), ms_since(t0) / 1000);
  return 0;
}

int cmd_experiment(Args a) {
  const auto t0 = std::chrono::steady_clock::now();
  if (a.full) {
    a.backgrounds = {"steps", "pillars", "tabletop"};
    a.camera_list = {1, 2};
    a.detectors = {"vcloud", "gpd"};
    if (!a.rounds_set) a.rounds = 10;
  } else if (!a.rounds_set) {
    a.rounds = 2;
  }
  // Everything is checked before the first trial runs.
  bench::ExperimentParams p;
  p.protocol = bench::protocol_from_name(a.protocol);
  p.rounds = a.rounds;
  p.trials = a.trials;
  p.first_seed = a.seed == 1 ? 1000 : a.seed;  // 1 is the render default; experiments evaluate
  p.jobs = a.jobs;
  p.skip_background = a.skip_background;
  p.clearance = a.clearance;
  p.scorer = a.scorer;
  p.oracle_k = a.oracle_k;
  p.validate();
  std::vector<bench::StageSpec> stages;
  const std::string scenes = (fs::path(VGRASP_SOURCE_DIR) / "scenes").string();
  const bool hardware = a.backend == "hardware";
  if (hardware && p.scorer != "onnx")
    throw Error("--scorer " + p.scorer +
                ": oracles need simulation ground truth; the hardware backend has none");
#ifdef VGRASP_HAVE_ROS
  std::unique_ptr<hardware::HardwareConfig> hw;
  if (hardware) {
    if (a.hardware_config.empty()) throw Error("--backend hardware needs --hardware-config FILE");
    hw = std::make_unique<hardware::HardwareConfig>(
        hardware::load_hardware_config(a.hardware_config));
    if (p.jobs != 1)
      throw Error("--jobs: the hardware backend runs one round at a time (--jobs 1)");
    const std::string name = sim::load_scene(hw->scene).name;
    for (const auto& b : a.backgrounds)
      if (b != name)
        throw Error("--backgrounds: the set-up in " + a.hardware_config + " is '" + name +
                    "', not '" + b + "'");
  }
#else
  if (hardware)
    throw Error("--backend hardware: this build has no ROS1 support (run tools/setup.sh, rebuild)");
#endif
  for (const auto& b : a.backgrounds) {
    sim::SceneConfig cfg = sim::load_scene(sim::scene_file(scenes, b));
#ifdef VGRASP_HAVE_ROS
    if (hw) cfg = sim::load_scene(hw->scene);
#endif
    for (int c : a.camera_list) {
      if (c > static_cast<int>(cfg.cameras.size()))
        throw Error("--cameras: background '" + b + "' has " + std::to_string(cfg.cameras.size()) +
                    " camera(s), not " + std::to_string(c));
      for (const auto& d : a.detectors) stages.push_back({b, c, detector_from_name(d)});
    }
    // The drop box must be reachable: IK of the release pose over it, before any trial.
    const sim::ObjectPool pool = sim::load_pool(cfg.pool_file);
    sim::WorldOptions wo;
    wo.num_objects = 0;
    wo.settle = false;
    sim::World w(cfg, pool, p.first_seed, wo);
    if (!sim::drop_pose_reachable(w, GripperGeometry{}, sim::ExecutionParams{}))
      throw input_error(sim::scene_file(scenes, b), "box.center",
                        "the arm cannot reach over the drop box from its base");
  }
  bench::DetectorSetup ds;
  ds.model_path = a.model.empty()
                      ? (fs::path(VGRASP_SOURCE_DIR) / "models/classifier/lenet_15ch.onnx").string()
                      : a.model;
  ds.params.perception.candidates.num_candidates = a.candidates;
  if (a.clearance) {
    ds.params.perception.candidates.approach_sweep = ds.params.pregrasp;
    ds.params.perception.candidates.reject_background_closing = true;
  }
  if (!a.weights.empty()) {
    const auto v = numbers("--weights", a.weights);
    if (v.size() != 4)
      throw Error("--weights: expected four comma-separated numbers, got '" + a.weights + "'");
    ds.params.weights = {v[0], v[1], v[2], v[3]};
  }
  ds.params.validate();
  const std::string out = a.out == "out/render" ? "results/experiment" : a.out;
  sim::SimRoundOptions so;
  so.scenes_dir = scenes;
  so.noise = a.noise;
  so.completeness_height = a.completeness_height;
  so.diagnose = a.diagnose;
  bench::RoundSourceFactory source = [so] { return std::make_unique<sim::SimRoundSource>(so); };
#ifdef VGRASP_HAVE_ROS
  std::unique_ptr<hardware::Operator> op;
  if (hw) {
    if (a.assume_yes) {
      std::fprintf(stderr, "vgrasp: --assume-yes: nobody confirms motions or judges attempts\n");
      op = std::make_unique<hardware::ScriptedOperator>();
    } else {
      op = std::make_unique<hardware::TerminalOperator>();
    }
    const double h = a.completeness_height;
    source = [&hw, &op, h] { return std::make_unique<hardware::HardwareRoundSource>(*hw, *op, h); };
  }
#endif
  const int ran = bench::run_experiment(stages, p, bench::classifier_detectors(ds), source, out);
  const auto summary = bench::summarise((fs::path(out) / "trials.jsonl").string(),
                                        (fs::path(out) / "timings.jsonl").string());
  const std::string md = bench::table2_markdown(summary);
  write_file_atomic((fs::path(out) / "table2.md").string(), md);
  write_file_atomic((fs::path(out) / "table2.csv").string(), bench::table2_csv(summary));
  write_file_atomic((fs::path(out) / "failures.md").string(),
                    bench::failure_breakdown_markdown(summary));
  std::printf("%s\n%s", md.c_str(), bench::failure_breakdown_markdown(summary).c_str());
  std::printf(
      "\n%d stage(s) x %d round(s), protocol %s, seeds %llu..%llu; %d round(s) run now, the "
      "rest from the log; %.0f s\nwrote %s/{trials.jsonl, timings.jsonl, table2.md, "
      "table2.csv, failures.md}\n",
      static_cast<int>(stages.size()), p.rounds, a.protocol.c_str(),
      static_cast<unsigned long long>(p.first_seed),
      static_cast<unsigned long long>(p.first_seed + p.rounds - 1), ran, ms_since(t0) / 1000,
      out.c_str());
  return 0;
}

// Table 2 recomputed from an experiment folder's logs alone (trials.jsonl, timings.jsonl).
int cmd_table2(const Args& a) {
  const std::string out = a.out == "out/render" ? "results/experiment" : a.out;
  const auto summary = bench::summarise((fs::path(out) / "trials.jsonl").string(),
                                        (fs::path(out) / "timings.jsonl").string());
  const std::string md = bench::table2_markdown(summary);
  write_file_atomic((fs::path(out) / "table2.md").string(), md);
  write_file_atomic((fs::path(out) / "table2.csv").string(), bench::table2_csv(summary));
  write_file_atomic((fs::path(out) / "failures.md").string(),
                    bench::failure_breakdown_markdown(summary));
  std::printf("%s\n%s", md.c_str(), bench::failure_breakdown_markdown(summary).c_str());
  return 0;
}

int cmd_scenes() {
  for (const auto& e : fs::directory_iterator(fs::path(VGRASP_SOURCE_DIR) / "scenes"))
    if (e.path().extension() == ".yaml" && e.path().stem().string().rfind("rig", 0) != 0)
      std::printf("%s\n", e.path().stem().c_str());
  return 0;
}

}  // namespace

int cmd_board(const Args& a) {
  if (a.out == "out/render") throw Error("board: --out FILE.png is required");
  const hardware::BoardSpec b =
      a.board.empty() ? hardware::BoardSpec{} : hardware::parse_board("--board", a.board);
  const hardware::Image img = hardware::board_image(b, a.ppm);
  hardware::write_image(a.out, img);
  std::printf(
      "wrote %s: %d x %d px, %dx%d squares of %.1f mm, markers %.1f mm (%s); print at "
      "%.0f px/m and measure the squares\n",
      a.out.c_str(), img.width, img.height, b.squares_x, b.squares_y, 1000 * b.square,
      1000 * b.marker, b.dictionary.c_str(), a.ppm);
  return 0;
}

int cmd_calibrate(const Args& a) {
  if (a.image.empty()) throw Error("calibrate: --image FILE is required");
  if (a.board_pose.empty())
    throw Error(
        "calibrate: --board-pose x,y,z,roll,pitch,yaw (the board in the world) is required");
  if (a.out == "out/render") throw Error("calibrate: --out FILE.json is required");
  const auto k = numbers("--intrinsics", a.intrinsics);
  if (k.size() != 4 || !(k[0] > 0 && k[1] > 0))
    throw Error(
        "--intrinsics: expected fx,fy,cx,cy in pixels (camera_info K[0], K[4], K[2], K[5])");
  const hardware::BoardSpec b =
      a.board.empty() ? hardware::BoardSpec{} : hardware::parse_board("--board", a.board);
  const Eigen::Isometry3d T_world_board = hardware::parse_pose("--board-pose", a.board_pose);
  const hardware::Image img = hardware::read_image(a.image);
  Intrinsics K{img.width, img.height, k[0], k[1], k[2], k[3]};
  const auto det = hardware::detect_board(img, K, b);
  if (!det)
    throw Error(a.image + ": no ChArUco board of " + std::to_string(b.squares_x) + "x" +
                std::to_string(b.squares_y) + " squares (" + b.dictionary +
                ") found (need 6 corners); check --board and the lighting");
  hardware::CameraCalibration c;
  c.camera = a.camera;
  c.T_world_cam = T_world_board * det->T_cam_board.inverse();
  c.corners = det->corners;
  c.rms_pixels = det->rms_pixels;
  hardware::write_calibration(a.out, c);
  const Eigen::Vector3d t = c.T_world_cam.translation();
  std::printf(
      "%s: board found (%d corners, reprojection %.2f px); camera at (%.4f, %.4f, %.4f) m "
      "in the world; wrote %s\n",
      a.camera.c_str(), c.corners, c.rms_pixels, t.x(), t.y(), t.z(), a.out.c_str());
  return 0;
}

int main(int argc, char** argv) {
  try {
    const Args a = parse(argc, argv);
    if (a.cmd == "render") return cmd_render(a);
    if (a.cmd == "scenes") return cmd_scenes();
    if (a.cmd == "perceive") return cmd_perceive(a);
    if (a.cmd == "perception-report") return cmd_report(a);
    if (a.cmd == "training-data") return cmd_training_data(a);
    if (a.cmd == "experiment") return cmd_experiment(a);
    if (a.cmd == "table2") return cmd_table2(a);
    if (a.cmd == "calibrate") return cmd_calibrate(a);
    if (a.cmd == "board") return cmd_board(a);
    if (a.cmd == "-h" || a.cmd == "--help" || a.cmd == "help") {
      std::cout << kUsage;
      return 0;
    }
    throw Error("unknown command '" + a.cmd + "'\n" + kUsage);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "vgrasp: error: %s\n", e.what());
    return 1;
  }
}
