// The clearing experiments of the paper (§4.2-4.3; DESIGN.md §5), run on any Backend: stages of
// background x cameras x detector, rounds of trials, attempts and successes counted as the paper
// counts them, a trial log from which every reported number is recomputed, and resumption of a
// killed experiment from that log.
//
// Counting (paper §4.2-4.3):
//  - a trial: observe, detect; if a grasp comes out it is executed — an attempt — and a success if
//    the object ends in the box; if none comes out the robot does not move, the trial counts but
//    is not an attempt, and the next trial perceives again (step VIII);
//  - a planning failure (no IK / no path) is neither a trial nor an attempt: the same trial detects
//    again (at most max_planning_failures times, then the trial ends as "no grasp").
// Protocols: paper — 10 trials per round (the round also ends when the field is clear); thesis
// (seed 001 §4) — until clear, 3 failed attempts in a row or 3 detections in a row without a grasp;
// VGN — until clear or 2 failed attempts in a row. `trials` caps the thesis and VGN rounds.
//
// Files: OUT/rounds/<stage>_r<k>.jsonl (one per finished round, written atomically: the resume
// points), merged into OUT/trials.jsonl (deterministic: same seeds and config -> the same bytes)
// and OUT/timings.jsonl (wall times, which vary from run to run, so they live apart).
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "vgrasp/bench/backend.h"
#include "vgrasp/core/detector.h"

namespace vgrasp::bench {

enum class Protocol { Paper, Thesis, Vgn };
Protocol protocol_from_name(const std::string& name);  // "paper", "thesis", "vgn"; throws
const char* protocol_name(Protocol p);

struct StageSpec {
  std::string background;  // scene name: steps, pillars, tabletop
  int cameras = 1;
  DetectorKind detector = DetectorKind::VCloud;
  std::string id() const;  // "steps-1cam-vcloud"
};

struct ExperimentParams {
  Protocol protocol = Protocol::Paper;
  int rounds = 10;             // paper §4.2: ten rounds per stage
  int trials = 10;             // paper §4.2: ten trials per round (a cap for thesis / VGN)
  uint64_t first_seed = 1000;  // round k uses seed first_seed + k, the same for every stage
  int max_planning_failures = 3;
  int jobs = 1;          // worker processes over rounds; the log does not depend on it
  bool progress = true;  // a progress line on stderr
  // Step IV skips samples on the background (Round::background(); core/background.h). Not the
  // paper's method: an extension, recorded in the round record, off by default.
  bool skip_background = false;
  // Step IV's clearance tests (core/hand_clearance.h: the swept approach, no closing on the
  // background; samples off the background too). The detectors' CandidateParams must carry them
  // (the CLI's --clearance sets both); recorded in the round record, off by default (issue 13).
  bool clearance = false;
  // Step VI: "onnx" (the detector's own classifier) or an oracle from the round's ground truth,
  // rebuilt at every detection (Round::oracle; core/grasp_scorer.h). Recorded in every record.
  std::string scorer = "onnx";
  int oracle_k = 1;  // oracle-physics: candidates labelled in the detector's ranking until K pass
  void validate() const;
};

// One round's world, as a backend provides it.
class Round {
 public:
  virtual ~Round() = default;
  virtual Backend& backend() = 0;
  virtual int objects_placed() const = 0;
  virtual int objects_in_field() const = 0;  // placed and not yet removed
  // Paper eq. 3 for the observation (the backend knows its empty field).
  virtual double completeness(const Observation& obs) = 0;
  // The empty field as a background model, for ExperimentParams::skip_background; nullptr when
  // the round cannot tell.
  virtual const BackgroundModel* background() { return nullptr; }
  // An oracle scorer ("oracle-geometric", "oracle-physics") from the round's ground truth as it
  // is now; nullptr when the backend has no ground truth (hardware).
  virtual std::unique_ptr<GraspScorer> oracle(const std::string& /*name*/, int /*k*/) {
    return nullptr;
  }
};

// Makes the rounds of one process (an EGL context, a loaded pool, ...). Called once per worker
// after it starts, so nothing it owns is shared between processes.
class RoundSource {
 public:
  virtual ~RoundSource() = default;
  virtual std::unique_ptr<Round> make(const StageSpec& stage, uint64_t seed) = 0;
};
using RoundSourceFactory = std::function<std::unique_ptr<RoundSource>()>;

// The detectors of one process: made once per worker after it starts (a loaded classifier).
class DetectorSource {
 public:
  virtual ~DetectorSource() = default;
  virtual const GraspDetector& detector(const StageSpec& stage) = 0;
};
using DetectorSourceFactory = std::function<std::unique_ptr<DetectorSource>()>;

// The real detectors (detector.h) sharing one ONNX classifier.
struct DetectorSetup {
  DetectorParams params;
  std::string model_path;  // ONNX classifier (classifier.h)
};
DetectorSourceFactory classifier_detectors(const DetectorSetup& setup);

// The JSON lines of one round: deterministic records, and the wall times.
struct RoundLog {
  std::vector<std::string> trials, timings;
};
RoundLog run_round(const StageSpec& stage, int round, uint64_t seed, Round& r,
                   const GraspDetector& det, const ExperimentParams& p);

// Runs every (stage, round) not already in OUT/rounds, then writes OUT/trials.jsonl and
// OUT/timings.jsonl. Returns the number of rounds run now (0: everything was in the log).
int run_experiment(const std::vector<StageSpec>& stages, const ExperimentParams& p,
                   const DetectorSourceFactory& detectors, const RoundSourceFactory& source,
                   const std::string& out_dir);

// Table 2, recomputed from the log alone.
struct StageSummary {
  StageSpec stage;
  int rounds = 0, trials = 0, attempts = 0, removed = 0, planning_failures = 0, placed = 0;
  int detections = 0, no_grasp = 0;
  int faults = 0;                          // backend faults (hardware): each ended its round early
  double completeness = 0;                 // mean over rounds
  double seconds_detection = 0;            // mean calculation time per detection (from timings)
  double seconds_execution = 0;            // mean robot time per attempt
  long candidates = 0, after_filters = 0;  // summed over detections
  std::vector<std::pair<std::string, int>> outcomes;  // attempt outcomes and their counts
  // With --diagnose: attempts labelled, and how the free-hand physics label and the geometric
  // label judged the grasps that failed under the arm.
  int diagnosed = 0, failed_free_hand_ok = 0, failed_geometric_ok = 0, succeeded_free_hand_ok = 0;
  int succeeded_diagnosed = 0;
  // Where label and arm disagree: the arm's outcome when the free hand lifted the object but the
  // arm failed, and the free hand's outcome when the arm succeeded but the free hand did not.
  std::vector<std::pair<std::string, int>> label_yes_arm_failed, label_no_arm_succeeded;
  // Detections that gave no grasp, by the stage at which the last candidate was lost.
  std::vector<std::pair<std::string, int>> lost_at;
  // Share of labelled attempts where the free-hand label and the arm's outcome agree.
  double label_agreement() const {
    const int failed = diagnosed - succeeded_diagnosed;
    return diagnosed ? double(succeeded_free_hand_ok + failed - failed_free_hand_ok) / diagnosed
                     : 0;
  }
  // N as the paper counts it (hand poses, candidates.h), summed; 0 in logs written before that
  // counting, whose share is then over the collision-free hands.
  long poses = 0;
  std::string scorer;  // "onnx" in logs that predate scorers; "mixed" if records disagree
  int oracle_k = 0;    // oracle-physics' K (0: not that scorer)
  double success_rate() const { return attempts ? double(removed) / attempts : 0; }
  double removed_share() const { return placed ? double(removed) / placed : 0; }
  // Paper §4.6: the share of the N candidates that is fed to the classifier.
  double classifier_share() const {
    const long n = poses > 0 ? poses : candidates;
    return n ? double(after_filters) / n : 0;
  }
};
// Reads trials.jsonl (and timings.jsonl if present); throws naming the file and line if malformed.
std::vector<StageSummary> summarise(const std::string& trials_jsonl,
                                    const std::string& timings_jsonl);
std::string table2_markdown(const std::vector<StageSummary>& s);
std::string table2_csv(const std::vector<StageSummary>& s);
std::string failure_breakdown_markdown(const std::vector<StageSummary>& s);

}  // namespace vgrasp::bench
