// Paper step VI: the LeNet grasp classifier. The network is an ONNX file (trained by
// tools/train_classifier.py, shipped in models/classifier/) read by OpenCV's dnn module and run by
// oneDNN when it is a plain chain of convolutions, max pools, ReLUs and dense layers (the LeNet;
// 2.9x faster) or by OpenCV otherwise (the PointNet). Its input is a batch of grasp images
// [n][channels][pixels][pixels]; its output two logits per image. The score is p(good) - p(bad) =
// tanh((l1 - l0) / 2), in [-1, 1] as the paper describes (§2.1 VI); candidates scoring <= 0 are
// dropped.
#pragma once

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "vgrasp/core/grasp_image.h"

namespace vgrasp {

// Which library runs the network. Auto: oneDNN when the model is a chain it runs and its logits
// equal OpenCV's on a probe batch (kRuntimeTolerance), else OpenCV. OneDnn: that or an error.
enum class ClassifierRuntime { Auto, OneDnn, OpenCv };
ClassifierRuntime classifier_runtime_from_name(const std::string& name);  // throws listing names
const char* classifier_runtime_name(ClassifierRuntime r);

// The largest difference between the two runtimes' logits accepted at load, relative to
// max(1, |logit|): float rounding in another order of summation (measured on the shipped model:
// bench/BENCHMARKS.md), not another network.
inline constexpr float kRuntimeTolerance = 1e-4f;

// The scorer's chunk on one oneDNN thread: 8 images cost per image what 32 do (0.66 vs 0.65 ms)
// and leave less padding in each thread's last chunk.
inline constexpr int kOneThreadChunk = 8;

class GraspClassifier {
 public:
  // Loads the model and checks at once that it takes [n, channels, pixels, pixels] and returns
  // [n, 2]; throws vgrasp::Error naming the file otherwise (missing, corrupt, wrong shape).
  GraspClassifier(const std::string& onnx_path, int channels, int pixels, int threads = 2,
                  ClassifierRuntime runtime = ClassifierRuntime::Auto);
  ~GraspClassifier();
  GraspClassifier(const GraspClassifier&) = delete;
  GraspClassifier& operator=(const GraspClassifier&) = delete;

  // Scores in [-1, 1], one per image, in batches of at most `batch`. Chunks of 32 keep OpenCV's
  // buffers in cache: 400 images go 1.6x faster in chunks of 32 than in one batch
  // (bench/BENCHMARKS.md, vgrasp_bench_classifier).
  std::vector<float> score(const std::vector<GraspImage>& images, int batch = 32) const;
  // Scores of the first n images of `images`, a batch buffer with room for `rows` >= n images
  // [rows][channels][pixels][pixels]: step VI's path, which makes its images straight into it. On
  // oneDNN every batch runs at `rows` images, those past n blanked here, so that a score does not
  // depend on how many were scored with it. slot < 0: on the classifier's threads, one call at a
  // time; slot >= 0 (oneDNN): on one thread with that slot's memory, so that callers on different
  // slots run at once (the scorer's threads, each making its own chunk's images meanwhile).
  void score_into(float* images, int n, int rows, float* scores, int slot = -1) const;
  const std::string& path() const { return path_; }
  // The runtime that runs the network (OneDnn or OpenCv), and why not oneDNN when not.
  ClassifierRuntime runtime() const;
  const std::string& why_not_onednn() const;
  int channels() const { return channels_; }
  int pixels() const { return pixels_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string path_;
  int channels_, pixels_;
};

// The input a model takes, of those GraspImageMaker makes: 15, 17 or 3 channels of `pixels`
// (60: paper §2.4), or the point list (4 channels of kPointListSide); tried in that order on one
// all-zero input each. Throws naming the file when it takes none of them.
struct ClassifierInput {
  int channels = 0, pixels = 0;
};
ClassifierInput classifier_input(const std::string& onnx_path, int pixels = 60);

// The paper's mapping of the two logits to a score.
inline float logits_to_score(float bad, float good) { return std::tanh(0.5f * (good - bad)); }

}  // namespace vgrasp
