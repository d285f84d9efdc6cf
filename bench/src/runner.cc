#include "vgrasp/bench/runner.h"

#include <filesystem>
#include <fstream>

#include "vgrasp/core/atomic_file.h"
#include "vgrasp/core/classifier.h"
#include "vgrasp/core/error.h"
#include "vgrasp/core/grasp_image.h"
#include "vgrasp/core/worker_processes.h"

namespace fs = std::filesystem;

namespace vgrasp::bench {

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
    for (const auto& r : log.trials) text += to_json_line(r) + "\n";
    text += "#timings\n";
    for (const auto& t : log.timings) text += to_json_line(t) + "\n";
    write_file_atomic(round_file(out, stage, k), text);
    done();
  }
}

class ClassifierDetectors final : public DetectorSource {
 public:
  explicit ClassifierDetectors(const DetectorSetup& s)
      : clf_(s.model_path, GraspImageParams{}.channels, s.params.perception.visibility.image_pixels,
             s.params.perception.candidates.threads),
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
  // A bad model fails here, not in a worker.
  GraspClassifier probe(setup.model_path, GraspImageParams{}.channels,
                        setup.params.perception.visibility.image_pixels, 1);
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
      TrialRecord head;
      try {
        head = trial_record_from_json(first, f, 1);
      } catch (const Error&) {
        throw input_error(f, "line 1", "not a JSON round record");
      }
      // A round ended by a fault at its first observation has no head: nothing to compare.
      const std::string was = head.event == TrialEvent::Round ? head.scorer : "onnx";
      const bool was_clearance = head.event == TrialEvent::Round && head.clearance;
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

}  // namespace vgrasp::bench
