// Step VI's network on oneDNN (Intel's deep-learning primitives, Debian's libdnnl): the LeNet of
// the paper (§2.4) and any other plain chain of convolutions, max pools, ReLUs and dense layers,
// with the weights OpenCV's ONNX importer read. oneDNN's blocked kernels run the 17-channel LeNet
// 2.6x faster than OpenCV's dnn on this machine (0.70 vs 1.85 ms per image on one core;
// bench/BENCHMARKS.md). Private to core: classifier.cc chooses it when the model is such a chain
// and its logits equal OpenCV's on a probe batch.
#pragma once

#include <memory>
#include <opencv2/dnn.hpp>
#include <string>

namespace vgrasp {

class OnednnNet {
 public:
  // The chain of `net`, or nullptr with `why` set when it holds a layer this runtime does not
  // run (then OpenCV runs the model).
  static std::unique_ptr<OnednnNet> from(cv::dnn::Net& net, int channels, int pixels,
                                         std::string& why);
  ~OnednnNet();
  OnednnNet(const OnednnNet&) = delete;
  OnednnNet& operator=(const OnednnNet&) = delete;

  // Logits [n][outputs] of n images [n][channels][pixels][pixels] (row-major floats), on
  // `threads` threads, with the activations and scratch memory of `slot`: calls with different
  // slots may run at once (each primitive gets its own scratchpad), calls with one slot may not.
  void forward(const float* images, int n, float* logits, int threads, int slot) const;
  int outputs() const;

 private:
  struct Impl;
  explicit OnednnNet(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace vgrasp
