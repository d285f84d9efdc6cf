// Benchmark of paper step VI: grasp images per second (core/grasp_image.h) on the
// candidates of a rendered round, and classifier images per second (core/classifier.h, the shipped
// ONNX LeNet on OpenCV's dnn and on oneDNN, with their largest score difference) for batches the
// size the paper's method feeds (~130 survivors) and the reference feeds (~400), with 1 and 2
// threads. Medians over repetitions.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "bench_util.h"
#include "vgrasp/core/classifier.h"
#include "vgrasp/core/grasp_image.h"
#include "vgrasp/core/perception.h"
#include "vgrasp/sim/egl_context.h"
#include "vgrasp/sim/observed_round.h"
#include "vgrasp/sim/sim_backend.h"
#include "vgrasp/sim/world.h"

using namespace vgrasp;
using namespace vgrasp::benchutil;

namespace {

// Median ms to make one input (image or point list) per candidate, on one thread.
double input_ms(const GraspImageMaker& maker, const std::vector<GraspCandidate>& cands, int reps) {
  std::vector<double> t;
  for (int r = 0; r < reps; ++r) {
    const auto a = clk::now();
    for (const auto& c : cands) maker.make(c);
    t.push_back(ms_since(a));
  }
  return median(t) / static_cast<double>(cands.size());
}

// The model on the reference's batch (400 inputs) in chunks of 32, on 1 and 2 threads, with each
// runtime that runs it (classifier.h); the largest score difference between the runtimes.
void time_model(const std::string& file, const char* name, int channels, int pixels,
                const GraspImageMaker& maker, const std::vector<GraspCandidate>& cands, int reps,
                const char* unit) {
  std::vector<GraspImage> b;
  for (size_t i = 0; i < 400; ++i) b.push_back(maker.make(cands[i % cands.size()]));
  std::vector<float> reference;
  for (ClassifierRuntime rt : {ClassifierRuntime::OpenCv, ClassifierRuntime::Auto})
    for (int threads : {1, 2}) {
      const GraspClassifier clf(file, channels, pixels, threads, rt);
      if (rt == ClassifierRuntime::Auto && clf.runtime() == ClassifierRuntime::OpenCv) {
        std::printf("%s: no oneDNN (%s)\n", name, clf.why_not_onednn().c_str());
        break;
      }
      const std::vector<float> s = clf.score(b, 32);  // warm-up
      std::vector<double> t;
      for (int r = 0; r < reps; ++r) {
        const auto a = clk::now();
        clf.score(b, 32);
        t.push_back(ms_since(a));
      }
      const char* rn = classifier_runtime_name(clf.runtime());
      std::printf(
          "%s on %s, %d thread(s), 400 %s in chunks of 32: %.1f ms, %.0f %s/s, %.3f ms each\n",
          name, rn, threads, unit, median(t), 400000.0 / median(t), unit, median(t) / 400);
      if (reference.empty()) reference = s;
      float worst = 0;
      int sign_changes = 0;
      for (size_t i = 0; i < s.size(); ++i) {
        worst = std::max(worst, std::abs(s[i] - reference[i]));
        sign_changes += (s[i] > 0) != (reference[i] > 0);
      }
      std::printf(
          "  largest score difference to OpenCV on 1 thread: %.3g, sign changes %d of %zu\n",
          static_cast<double>(worst), sign_changes, s.size());
    }
}

// The paper's 15-channel LeNet over batch sizes (the method's ~130, the reference's ~400) and
// chunk sizes; false if a score is missing.
bool time_lenet15(const std::string& model, const std::vector<GraspImage>& images, int reps) {
  std::printf("%-8s %8s %8s %14s %14s\n", "threads", "batch", "chunk", "ms per batch", "images/s");
  for (int threads : {1, 2}) {
    const GraspClassifier clf(model, 15, 60, threads);
    for (int batch : {130, 400})
      for (int chunk : {32, 64, batch}) {
        std::vector<GraspImage> b;
        for (int i = 0; i < batch; ++i) b.push_back(images[static_cast<size_t>(i) % images.size()]);
        clf.score(b, chunk);  // warm-up: OpenCV dnn allocates its buffers on the first call
        std::vector<double> t;
        for (int r = 0; r < reps; ++r) {
          const auto a = clk::now();
          const auto s = clf.score(b, chunk);
          t.push_back(ms_since(a));
          if (s.size() != b.size()) return false;
        }
        const double m = median(t);
        std::printf("%-8d %8d %8d %14.1f %14.0f\n", threads, batch, chunk, m, 1000.0 * batch / m);
      }
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  const int reps = argc > 1 ? std::max(3, std::atoi(argv[1])) : 10;
  const std::string root = VGRASP_SOURCE_DIR;
  const std::string model = root + "/models/classifier/lenet_15ch.onnx";
  sim::EglContext egl;
  const sim::ObservedRound round(root + "/scenes/steps.yaml", 0, 200, egl);
  const auto& obs = round.obs;
  PerceptionParams pp;
  pp.apply_visibility_filters = false;
  Rng rng(200, 11);
  const PerceptionResult res = perceive(obs.frames, pp, rng);
  const auto& cands = res.candidates;
  if (cands.empty()) {
    std::fprintf(stderr, "no candidates in the benchmark round\n");
    return 1;
  }
  std::printf("vgrasp classifier benchmark: steps seed 200, %zu candidates, %d repetitions\n",
              cands.size(), reps);
  std::printf("models %s, lenet_17ch.onnx and pointnet_4ch.onnx\n\n", model.c_str());

  const GraspImageMaker maker(res.mapped_cloud, res.normals, *res.map, pp.gripper, {});
  const double img_ms = input_ms(maker, cands, reps);
  std::printf("grasp images (15 x 60 x 60), 1 thread: %.3f ms each, %.0f images/s\n", img_ms,
              1000.0 / img_ms);
  // The 17-channel variant: the 15 and the approach corridor's fill and unknown share.
  GraspImageParams p17;
  p17.channels = 17;
  const GraspImageMaker maker17(res.mapped_cloud, res.normals, *res.map, pp.gripper, p17);
  const double ms17 = input_ms(maker17, cands, reps);
  std::printf("grasp images (17 x 60 x 60), 1 thread: %.3f ms each, %.0f images/s\n\n", ms17,
              1000.0 / ms17);
  time_model(root + "/models/classifier/lenet_17ch.onnx", "lenet_17ch.onnx", 17, 60, maker17, cands,
             reps, "images");
  // The point lists (channels 4) and the PointNet on them, on the same candidates.
  GraspImageParams pp4;
  pp4.channels = 4;
  pp4.pixels = kPointListSide;
  const GraspImageMaker maker4(res.mapped_cloud, res.normals, *res.map, pp.gripper, pp4);
  const double ms4 = input_ms(maker4, cands, reps);
  std::printf("\npoint lists (4 x 16 x 16), 1 thread: %.3f ms each, %.0f lists/s\n", ms4,
              1000.0 / ms4);
  time_model(root + "/models/classifier/pointnet_4ch.onnx", "pointnet_4ch.onnx", 4, kPointListSide,
             maker4, cands, reps, "lists");
  std::printf("\nlenet_15ch.onnx (the paper's input):\n");
  std::vector<GraspImage> images;
  for (const auto& c : cands) images.push_back(maker.make(c));
  return time_lenet15(model, images, reps) ? 0 : 1;
}
