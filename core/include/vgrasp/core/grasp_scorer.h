// Paper step VI behind one interface: something that says how good each candidate grasp is. The
// paper's LeNet on grasp images (ClassifierScorer, an ONNX model through classifier.h) is one
// scorer; the simulation provides oracle scorers from ground truth (sim/oracle_scorer.h), chosen
// explicitly to bound what the rest of the pipeline can do with perfect scoring (docs/design.md §2:
// ground truth never reaches a detector otherwise). The scorer's name goes into every trial record.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "vgrasp/core/candidates.h"
#include "vgrasp/core/perception.h"

namespace vgrasp {

struct ScorerStats {
  int scored = 0;  // candidates the scorer looked at (fewer than given when it stops early)
  double seconds_images = 0, seconds_scoring = 0;
};

class GraspScorer {
 public:
  virtual ~GraspScorer() = default;
  // Recorded in every trial record: "onnx", "oracle-geometric", "oracle-physics".
  virtual std::string name() const = 0;
  // 0: the scorer scores every candidate it is given (cheap per candidate). K > 0: it is costly per
  // candidate, scores them in the order given and stops after K positive ones; the detector then
  // hands it only candidates the arm can reach, in its own ranking with the score left out.
  virtual int max_positives() const { return 0; }
  // One score in [-1, 1] per candidate, in order; > 0 means a good grasp (paper §2.1 VI keeps
  // those). Candidates left unscored after an early stop get 0. `perception` is the detection's
  // steps I-V (map, mapped cloud, normals) for scorers that look at the data.
  virtual std::vector<float> score(const std::vector<GraspCandidate>& candidates,
                                   const PerceptionResult& perception,
                                   ScorerStats* stats = nullptr) const = 0;
};

class GraspClassifier;

// The paper's scorer: GPD-style grasp images (grasp_image.h) of every candidate, built on
// `threads` threads straight into a batch buffer of `batch` images that the LeNet then scores,
// chunk by chunk. The buffer and the images' scratch are kept between detections (fresh pages for
// every image cost about as much as making it); one detection at a time uses them.
class ClassifierScorer final : public GraspScorer {
 public:
  ClassifierScorer(const GraspClassifier& classifier, const GripperGeometry& g, int batch = 32,
                   int threads = 2);
  ~ClassifierScorer() override;
  std::string name() const override { return "onnx"; }
  std::vector<float> score(const std::vector<GraspCandidate>& candidates,
                           const PerceptionResult& perception,
                           ScorerStats* stats = nullptr) const override;

 private:
  const GraspClassifier& clf_;
  GripperGeometry g_;
  int batch_, threads_;
  struct Buffers;
  std::unique_ptr<Buffers> buffers_;
};

// The scorer names an experiment accepts (--scorer); throws listing them.
void check_scorer_name(const std::string& name);

}  // namespace vgrasp
