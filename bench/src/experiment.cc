#include "vgrasp/bench/experiment.h"

#include "vgrasp/bench/intervals.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "vgrasp/core/atomic_file.h"
#include "vgrasp/core/classifier.h"
#include "vgrasp/core/error.h"
#include "vgrasp/core/random.h"
#include "vgrasp/core/worker_processes.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace vgrasp::bench {

const char* outcome_name(Outcome o) {
  switch (o) {
    case Outcome::Success:
      return "success";
    case Outcome::PlanningFailure:
      return "planning failure";
    case Outcome::CollidedOnApproach:
      return "collided on approach";
    case Outcome::TouchedBeforeClosing:
      return "touched before closing";
    case Outcome::ClosedOnNothing:
      return "closed on nothing";
    case Outcome::DroppedWhileCarrying:
      return "dropped while carrying";
  }
  return "?";
}

Protocol protocol_from_name(const std::string& n) {
  if (n == "paper") return Protocol::Paper;
  if (n == "thesis") return Protocol::Thesis;
  if (n == "vgn") return Protocol::Vgn;
  throw Error("protocol: unknown name '" + n + "' (expected paper, thesis or vgn)");
}

const char* protocol_name(Protocol p) {
  switch (p) {
    case Protocol::Paper:
      return "paper";
    case Protocol::Thesis:
      return "thesis";
    case Protocol::Vgn:
      return "vgn";
  }
  return "?";
}

std::string StageSpec::id() const {
  return background + "-" + std::to_string(cameras) + "cam-" + detector_name(detector);
}

void ExperimentParams::validate() const {
  if (rounds <= 0 || rounds > 10000) throw Error("experiment: rounds must be in 1..10000");
  if (trials <= 0 || trials > 1000) throw Error("experiment: trials must be in 1..1000");
  if (max_planning_failures <= 0) throw Error("experiment: max_planning_failures must be >= 1");
  if (jobs <= 0 || jobs > 64) throw Error("experiment: jobs must be in 1..64");
  check_scorer_name(scorer);
  if (oracle_k <= 0 || oracle_k > 1000) throw Error("experiment: oracle_k must be in 1..1000");
}

namespace {

using clk = std::chrono::steady_clock;

json vec(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

json stage_json(const StageSpec& s) {
  return {{"background", s.background},
          {"cameras", s.cameras},
          {"detector", detector_name(s.detector)}};
}

}  // namespace

RoundLog run_round(const StageSpec& stage, int round, uint64_t seed, Round& r,
                   const GraspDetector& det, const ExperimentParams& p) {
  RoundLog log;
  Backend& be = r.backend();
  const json sj = stage_json(stage);
  // A fault ends the round with a record of where it happened (the backend has stopped the arm).
  auto record_fault = [&](const char* phase, int trial, int detection, const std::string& what) {
    log.trials.push_back(json{
        {"event", "fault"},
        {"stage", sj},
        {"round", round},
        {"trial", trial},
        {"detection", detection},
        {"phase", phase},
        {"detail", what}}.dump());
  };
  // The round's first observation gives eq. 3's completeness (the paper reports it per round).
  Observation obs;
  try {
    obs = be.observe();
  } catch (const BackendFault& e) {
    record_fault("observe", -1, -1, e.what());
    return log;
  }
  const double P = r.completeness(obs);
  json head{{"event", "round"},
            {"stage", sj},
            {"round", round},
            {"seed", seed},
            {"protocol", protocol_name(p.protocol)},
            {"objects_placed", r.objects_placed()},
            {"completeness", P}};
  if (p.skip_background) head["skip_background"] = true;  // absent: the paper's method
  if (p.clearance) head["clearance"] = true;              // absent: GPD's final-pose test only
  head["scorer"] = p.scorer;
  if (p.scorer == "oracle-physics") head["oracle_k"] = p.oracle_k;
  log.trials.push_back(head.dump());
  int failed_in_row = 0, empty_in_row = 0;
  bool first = true;
  for (int trial = 0; trial < p.trials; ++trial) {
    if (r.objects_in_field() == 0) break;  // cleared
    if (p.protocol == Protocol::Thesis && (failed_in_row >= 3 || empty_in_row >= 3)) break;
    if (p.protocol == Protocol::Vgn && failed_in_row >= 2) break;
    for (int detection = 0;; ++detection) {
      if (!first) {
        try {
          obs = be.observe();  // step VIII: perceive again (new noise, new candidates)
        } catch (const BackendFault& e) {
          record_fault("observe", trial, detection, e.what());
          return log;
        }
      }
      first = false;
      Rng rng(seed, 1000 + 16 * static_cast<uint64_t>(trial) + static_cast<uint64_t>(detection));
      const auto t0 = clk::now();
      DetectionContext ctx;
      ctx.background = p.skip_background || p.clearance ? r.background() : nullptr;
      if (p.clearance && !ctx.background)
        throw Error("experiment: --clearance needs the empty field, which the '" + be.name() +
                    "' backend cannot give");
      std::unique_ptr<GraspScorer> oracle;
      if (p.scorer != "onnx") {
        // Ground truth as it is now (objects removed or moved by earlier attempts).
        oracle = r.oracle(p.scorer, p.oracle_k);
        if (!oracle)
          throw Error("experiment: --scorer " + p.scorer + " needs ground truth, which the '" +
                      be.name() + "' backend does not have");
        ctx.scorer = oracle.get();
      }
      const Detection d = det.detect(obs.frames, be.kinematics(), be.joints(), rng, ctx);
      const double t_detect = std::chrono::duration<double>(clk::now() - t0).count();
      // Counts per stage, N as the paper counts it (poses; core/candidates.h).
      json rec{{"event", ""},
               {"stage", sj},
               {"round", round},
               {"trial", trial},
               {"detection", detection},
               {"scorer", d.stages.scorer},
               {"poses", d.stages.poses},
               {"candidates", d.stages.candidates},
               {"after_keypoints", d.stages.after_keypoints},
               {"after_filters", d.stages.after_filters},
               {"scored", d.stages.scored},
               {"classified_good", d.stages.classified_good},
               {"reachable", d.stages.reachable},
               {"lost_at", d.stages.lost_at}};
      json tim{{"stage", sj},
               {"round", round},
               {"trial", trial},
               {"detection", detection},
               {"seconds_detection", t_detect},
               {"seconds_perception", d.stages.seconds_perception},
               {"seconds_images", d.stages.seconds_images},
               {"seconds_classifier", d.stages.seconds_classifier},
               {"seconds_selection", d.stages.seconds_selection}};
      bool trial_over = true;
      if (!d.best) {
        rec["event"] = "no grasp";
        ++empty_in_row;
      } else {
        const SelectedGrasp& g = *d.best;
        rec["grasp"] = {{"position", vec(g.candidate.T_world_hand.translation())},
                        {"approach", vec(g.candidate.T_world_hand.linear().col(0))},
                        {"closing", vec(g.candidate.T_world_hand.linear().col(1))},
                        {"width", g.candidate.width},
                        {"value", g.value},
                        {"visibility", g.candidate.visibility},
                        {"score", g.candidate.score},
                        {"q", std::vector<double>(g.q.data(), g.q.data() + 6)}};
        const auto te = clk::now();
        AttemptResult a;
        try {
          a = be.execute(g);
        } catch (const BackendFault& e) {
          record_fault("execute", trial, detection, e.what());
          log.timings.push_back(tim.dump());
          return log;
        }
        tim["seconds_execution_wall"] = std::chrono::duration<double>(clk::now() - te).count();
        rec["outcome"] = outcome_name(a.outcome);
        rec["detail"] = a.detail;
        rec["robot_seconds"] = a.execution_seconds;
        if (a.label_physics >= 0) rec["label_physics"] = a.label_physics;
        if (a.label_geometric >= 0) rec["label_geometric"] = a.label_geometric;
        if (!a.label_physics_outcome.empty())
          rec["label_physics_outcome"] = a.label_physics_outcome;
        if (a.planning_failure()) {
          rec["event"] = "planning failure";
          trial_over = detection + 1 >= p.max_planning_failures;
          if (trial_over) ++empty_in_row;
        } else {
          rec["event"] = "attempt";
          rec["success"] = a.success();
          empty_in_row = 0;
          failed_in_row = a.success() ? 0 : failed_in_row + 1;
        }
      }
      rec["objects_in_field"] = r.objects_in_field();
      rec["trial_over"] = trial_over;
      log.trials.push_back(rec.dump());
      log.timings.push_back(tim.dump());
      if (trial_over) break;
    }
  }
  return log;
}

namespace {

std::string round_file(const std::string& out, const StageSpec& s, int k) {
  return (fs::path(out) / "rounds" / (s.id() + "_r" + std::to_string(k) + ".jsonl")).string();
}

// Runs the listed tasks in this process, each round written atomically as soon as it is done.
void run_tasks(const std::vector<std::pair<StageSpec, int>>& tasks, const ExperimentParams& p,
               const DetectorSourceFactory& dets, const RoundSourceFactory& factory,
               const std::string& out, const std::function<void()>& done) {
  if (tasks.empty()) return;
  const auto source = factory();
  const auto detectors = dets();
  for (const auto& [stage, k] : tasks) {
    const GraspDetector& det = detectors->detector(stage);
    const uint64_t seed = p.first_seed + static_cast<uint64_t>(k);
    const auto round = source->make(stage, seed);
    const RoundLog log = run_round(stage, k, seed, *round, det, p);
    std::string text;
    for (const auto& l : log.trials) text += l + "\n";
    text += "#timings\n";
    for (const auto& l : log.timings) text += l + "\n";
    write_file_atomic(round_file(out, stage, k), text);
    done();
  }
}

class ClassifierDetectors final : public DetectorSource {
 public:
  explicit ClassifierDetectors(const DetectorSetup& s)
      : clf_(s.model_path, 15, 60, 2),
        scorer_(clf_, s.params.perception.gripper),
        vcloud_(DetectorKind::VCloud, s.params, scorer_),
        gpd_(DetectorKind::Gpd, s.params, scorer_),
        heuristic_(DetectorKind::GpdHeuristic, s.params, scorer_) {}
  const GraspDetector& detector(const StageSpec& st) override {
    switch (st.detector) {
      case DetectorKind::VCloud:
        return vcloud_;
      case DetectorKind::Gpd:
        return gpd_;
      case DetectorKind::GpdHeuristic:
        return heuristic_;
    }
    return vcloud_;
  }

 private:
  GraspClassifier clf_;
  ClassifierScorer scorer_;
  Detector vcloud_, gpd_, heuristic_;
};

}  // namespace

DetectorSourceFactory classifier_detectors(const DetectorSetup& setup) {
  setup.params.validate();
  GraspClassifier probe(setup.model_path, 15, 60, 1);  // a bad model fails here, not in a worker
  return [setup] { return std::make_unique<ClassifierDetectors>(setup); };
}

int run_experiment(const std::vector<StageSpec>& stages, const ExperimentParams& p,
                   const DetectorSourceFactory& ds, const RoundSourceFactory& factory,
                   const std::string& out) {
  p.validate();
  if (stages.empty()) throw Error("experiment: no stages");
  fs::create_directories(fs::path(out) / "rounds");
  // Resume: a round whose file exists is done (files are only ever renamed into place complete) —
  // unless it was scored otherwise, which would mix two experiments in one table.
  std::vector<std::pair<StageSpec, int>> todo;
  for (const auto& s : stages)
    for (int k = 0; k < p.rounds; ++k) {
      const std::string f = round_file(out, s, k);
      if (!fs::exists(f)) {
        todo.emplace_back(s, k);
        continue;
      }
      std::ifstream in(f);
      std::string first;
      std::getline(in, first);
      std::string was = "onnx";
      bool was_clearance = false;
      try {
        const json h = json::parse(first);
        if (h.value("event", "") == "round") {
          was = h.value("scorer", "onnx");
          was_clearance = h.value("clearance", false);
        }
      } catch (const std::exception&) {
        throw input_error(f, "line 1", "not a JSON round record");
      }
      if (was_clearance != p.clearance)
        throw input_error(f, "clearance",
                          std::string("this round ran ") + (was_clearance ? "with" : "without") +
                              " --clearance, this run " + (p.clearance ? "with" : "without") +
                              " it; use another --out folder");
      if (was != p.scorer)
        throw input_error(f, "scorer",
                          "this round was scored by '" + was + "', this run asks for '" + p.scorer +
                              "'; use another --out folder");
    }
  const int total = static_cast<int>(stages.size()) * p.rounds;
  const int finished = total - static_cast<int>(todo.size());
  {
    ProgressLine progress("experiment: round", finished, total, p.progress);
    const int jobs = std::min<int>(p.jobs, static_cast<int>(todo.size()));
    if (jobs <= 1) {
      run_tasks(todo, p, ds, factory, out, [&] { progress.step(); });
    } else {
      // Rounds dealt round-robin, so each worker gets a mix of stages.
      const bool ok = run_worker_processes(
          jobs, "experiment",
          [&](int j, const std::function<void()>& tick) {
            std::vector<std::pair<StageSpec, int>> mine;
            for (size_t i = static_cast<size_t>(j); i < todo.size(); i += static_cast<size_t>(jobs))
              mine.push_back(todo[i]);
            run_tasks(mine, p, ds, factory, out, tick);
          },
          [&] { progress.step(); });
      if (!ok)
        throw Error(
            "experiment: a worker failed (see its message above); finished rounds are kept in " +
            out + "/rounds, run again to resume");
    }
  }
  // Merge in stage and round order.
  std::string trials, timings;
  for (const auto& s : stages)
    for (int k = 0; k < p.rounds; ++k) {
      const std::string f = round_file(out, s, k);
      std::ifstream in(f);
      if (!in) throw input_error(f, "", "cannot read the round log");
      std::string line;
      bool in_timings = false;
      while (std::getline(in, line)) {
        if (line == "#timings") {
          in_timings = true;
          continue;
        }
        (in_timings ? timings : trials) += line + "\n";
      }
    }
  write_file_atomic((fs::path(out) / "trials.jsonl").string(), trials);
  write_file_atomic((fs::path(out) / "timings.jsonl").string(), timings);
  return static_cast<int>(todo.size());
}

std::vector<StageSummary> summarise(const std::string& trials_path,
                                    const std::string& timings_path) {
  std::vector<StageSummary> out;
  std::map<std::string, size_t> index;
  std::map<std::string, int> rounds_seen;
  auto stage_of = [&](const json& j, const std::string& file, int line) -> StageSummary& {
    try {
      StageSpec s;
      s.background = j.at("background").get<std::string>();
      s.cameras = j.at("cameras").get<int>();
      s.detector = detector_from_name(j.at("detector").get<std::string>());
      const std::string id = s.id();
      auto it = index.find(id);
      if (it == index.end()) {
        it = index.emplace(id, out.size()).first;
        out.emplace_back();
        out.back().stage = s;
      }
      return out[it->second];
    } catch (const std::exception& e) {
      throw input_error(file, "stage", "line " + std::to_string(line) + ": " + e.what());
    }
  };
  std::map<std::string, std::map<std::string, int>> outcomes, label_yes, label_no, lost;
  std::map<std::string, double> robot_seconds;
  {
    std::ifstream in(trials_path);
    if (!in) throw input_error(trials_path, "", "cannot read the trial log");
    std::string text;
    int ln = 0;
    while (std::getline(in, text)) {
      ++ln;
      if (text.empty()) continue;
      json j;
      try {
        j = json::parse(text);
        StageSummary& s = stage_of(j.at("stage"), trials_path, ln);
        const std::string ev = j.at("event").get<std::string>();
        if (ev == "fault") {
          ++s.faults;
          continue;
        }
        if (ev == "round") {
          ++s.rounds;
          s.placed += j.at("objects_placed").get<int>();
          s.completeness += j.at("completeness").get<double>();
          s.oracle_k = std::max(s.oracle_k, j.value("oracle_k", 0));
          continue;
        }
        ++s.detections;
        {
          const std::string sc = j.value("scorer", "onnx");
          if (s.scorer.empty()) s.scorer = sc;
          if (s.scorer != sc) s.scorer = "mixed";
        }
        s.poses += j.value("poses", 0);
        s.candidates += j.at("candidates").get<int>();
        s.after_filters += j.at("after_filters").get<int>();
        if (ev == "attempt") {
          ++s.trials;
          ++s.attempts;
          s.removed += j.at("success").get<bool>();
          {
            // Drops are split by where the object went (not lifted, fell out while carried,
            // missed the box): they point at different parts of the execution.
            std::string o = j.at("outcome").get<std::string>();
            const std::string detail = j.value("detail", std::string());
            if (o == "dropped while carrying" && !detail.empty()) o += " (" + detail + ")";
            ++outcomes[s.stage.id()][o];
          }
          if (j.contains("label_physics")) {
            ++s.diagnosed;
            const bool ok = j.at("success").get<bool>();
            const bool phys = j.at("label_physics").get<int>() == 1;
            const bool geo = j.value("label_geometric", 0) == 1;
            if (ok) {
              ++s.succeeded_diagnosed;
              s.succeeded_free_hand_ok += phys;
              if (!phys)
                ++label_no[s.stage.id()][j.value("label_physics_outcome", std::string("?"))];
            } else {
              s.failed_free_hand_ok += phys;
              s.failed_geometric_ok += geo;
              if (phys) ++label_yes[s.stage.id()][j.at("outcome").get<std::string>()];
            }
          }
          robot_seconds[s.stage.id()] += j.at("robot_seconds").get<double>();
        } else if (ev == "planning failure") {
          ++s.planning_failures;
          if (j.at("trial_over").get<bool>()) {
            ++s.trials;
            ++s.no_grasp;
          }
        } else if (ev == "no grasp") {
          ++s.trials;
          ++s.no_grasp;
          ++lost[s.stage.id()][j.value("lost_at", std::string("?"))];
        } else {
          throw Error("unknown event '" + ev + "'");
        }
      } catch (const vgrasp::Error&) {
        throw;
      } catch (const std::exception& e) {
        throw input_error(trials_path, "", "line " + std::to_string(ln) + ": " + e.what());
      }
    }
  }
  std::map<std::string, std::pair<double, int>> det_time;
  if (!timings_path.empty() && fs::exists(timings_path)) {
    std::ifstream in(timings_path);
    std::string text;
    int ln = 0;
    while (std::getline(in, text)) {
      ++ln;
      if (text.empty()) continue;
      try {
        const json j = json::parse(text);
        auto& [sum, n] = det_time[stage_of(j.at("stage"), timings_path, ln).stage.id()];
        sum += j.at("seconds_detection").get<double>();
        ++n;
      } catch (const vgrasp::Error&) {
        throw;
      } catch (const std::exception& e) {
        throw input_error(timings_path, "", "line " + std::to_string(ln) + ": " + e.what());
      }
    }
  }
  for (auto& s : out) {
    const std::string id = s.stage.id();
    if (s.rounds) s.completeness /= s.rounds;
    if (det_time.count(id) && det_time[id].second)
      s.seconds_detection = det_time[id].first / det_time[id].second;
    if (s.attempts) s.seconds_execution = robot_seconds[id] / s.attempts;
    for (const auto& [k, v] : outcomes[id]) s.outcomes.emplace_back(k, v);
    for (const auto& [k, v] : label_yes[id]) s.label_yes_arm_failed.emplace_back(k, v);
    for (const auto& [k, v] : label_no[id]) s.label_no_arm_succeeded.emplace_back(k, v);
    for (const auto& [k, v] : lost[id]) s.lost_at.emplace_back(k, v);
  }
  return out;
}

namespace {
std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}
}  // namespace

std::string table2_markdown(const std::vector<StageSummary>& v) {
  std::ostringstream o;
  {
    std::string scorers;
    bool old_counting = false;
    for (const auto& s : v) {
      const std::string sc = (s.scorer.empty() ? std::string("onnx") : s.scorer) +
                             (s.oracle_k > 0 ? " (K = " + std::to_string(s.oracle_k) + ")" : "");
      if (scorers.find(sc) == std::string::npos) scorers += (scorers.empty() ? "" : ", ") + sc;
      old_counting |= s.detections > 0 && s.poses == 0;
    }
    o << "Step VI scorer: " << (scorers.empty() ? "onnx" : scorers) << ". "
      << (old_counting ? "Reach classifier: share of the collision-free hands (this log predates "
                         "counting N as hand poses)."
                       : "Reach classifier: share of N, the hand poses evaluated in step IV "
                         "(paper §4.6).")
      << "\n\n";
  }
  o << "| background | cameras | method | rounds | avg completeness | trials | attempts | removed "
       "| "
       "success rate [95 % CI] | objects removed [95 % CI] | avg calculation time (s) | reach "
       "classifier | planning failures |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  // Wilson intervals (intervals.h): attempts are the trials of the success rate, the placed
  // objects those of the removed share.
  auto with_ci = [](double rate, int k, int n) {
    const auto [lo, hi] = wilson_interval(k, n);
    return fmt("%.1f %%", 100 * rate) + " [" + fmt("%.0f", 100 * lo) + "–" + fmt("%.0f", 100 * hi) +
           "]";
  };
  for (const auto& s : v)
    o << "| " << s.stage.background << " | " << s.stage.cameras << " | "
      << detector_name(s.stage.detector) << " | " << s.rounds << " | "
      << fmt("%.1f %%", 100 * s.completeness) << " | " << s.trials << " | " << s.attempts << " | "
      << s.removed << " | " << with_ci(s.success_rate(), s.removed, s.attempts) << " | "
      << with_ci(s.removed_share(), s.removed, s.placed) << " | "
      << fmt("%.3f", s.seconds_detection) << " | " << fmt("%.1f %%", 100 * s.classifier_share())
      << " | " << s.planning_failures << " |\n";
  return o.str();
}

std::string table2_csv(const std::vector<StageSummary>& v) {
  std::ostringstream o;
  o << "background,cameras,method,rounds,avg_completeness,trials,attempts,removed,success_rate,"
       "objects_removed,avg_calculation_time_s,reach_classifier,planning_failures,placed,"
       "detections,success_rate_lo95,success_rate_hi95,objects_removed_lo95,objects_removed_hi95\n";
  for (const auto& s : v) {
    const auto [slo, shi] = wilson_interval(s.removed, s.attempts);
    const auto [rlo, rhi] = wilson_interval(s.removed, s.placed);
    o << s.stage.background << "," << s.stage.cameras << "," << detector_name(s.stage.detector)
      << "," << s.rounds << "," << fmt("%.4f", s.completeness) << "," << s.trials << ","
      << s.attempts << "," << s.removed << "," << fmt("%.4f", s.success_rate()) << ","
      << fmt("%.4f", s.removed_share()) << "," << fmt("%.4f", s.seconds_detection) << ","
      << fmt("%.4f", s.classifier_share()) << "," << s.planning_failures << "," << s.placed << ","
      << s.detections << "," << fmt("%.4f", slo) << "," << fmt("%.4f", shi) << ","
      << fmt("%.4f", rlo) << "," << fmt("%.4f", rhi) << "\n";
  }
  return o.str();
}

std::string failure_breakdown_markdown(const std::vector<StageSummary>& v) {
  std::ostringstream o;
  o << "| stage | attempts | outcome counts |\n|---|---|---|\n";
  for (const auto& s : v) {
    o << "| " << s.stage.id() << " | " << s.attempts << " | ";
    bool first = true;
    for (const auto& [k, n] : s.outcomes) {
      o << (first ? "" : ", ") << k << " " << n;
      first = false;
    }
    if (s.faults) o << (first ? "" : "; ") << "backend faults " << s.faults << " (rounds ended)";
    o << " |\n";
  }
  auto list = [](const std::vector<std::pair<std::string, int>>& v) {
    std::string t;
    for (const auto& [k, n] : v) t += (t.empty() ? "" : ", ") + k + " " + std::to_string(n);
    return t.empty() ? std::string("–") : t;
  };
  bool lost_any = false;
  for (const auto& s : v) lost_any |= !s.lost_at.empty();
  if (lost_any) {
    o << "\nDetections without a grasp, by the step that lost the last candidate:\n\n"
         "| stage | detections | no grasp, lost at |\n|---|---|---|\n";
    for (const auto& s : v)
      o << "| " << s.stage.id() << " | " << s.detections << " | " << list(s.lost_at) << " |\n";
  }
  bool any = false;
  for (const auto& s : v) any |= s.diagnosed > 0;
  if (any) {
    o << "\nDiagnosis (ground-truth labels of the executed grasps, `--diagnose`):\n\n"
         "| stage | attempts labelled | successes the free hand also lifts | failures the free "
         "hand lifts | failures GPD's geometric label calls good | free-hand label agrees with "
         "the arm | label yes, arm failed (arm's outcome) | label no, arm succeeded (free "
         "hand's outcome) |\n|---|---|---|---|---|---|---|---|\n";
    int n = 0, agree = 0;
    for (const auto& s : v) {
      o << "| " << s.stage.id() << " | " << s.diagnosed << " | " << s.succeeded_free_hand_ok
        << " | " << s.failed_free_hand_ok << " | " << s.failed_geometric_ok << " | "
        << fmt("%.1f %%", 100 * s.label_agreement()) << " | " << list(s.label_yes_arm_failed)
        << " | " << list(s.label_no_arm_succeeded) << " |\n";
      n += s.diagnosed;
      agree += static_cast<int>(std::lround(s.label_agreement() * s.diagnosed));
    }
    o << "\nOver all " << n << " labelled attempts the free-hand label agrees with the arm in "
      << agree << " (" << fmt("%.1f %%", n ? 100.0 * agree / n : 0.0) << ").\n";
  }
  return o.str();
}

}  // namespace vgrasp::bench
