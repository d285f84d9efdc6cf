#include "vgrasp/core/grasp_scorer.h"

#include <algorithm>
#include <chrono>
#include <mutex>

#include "vgrasp/base/error.h"
#include "vgrasp/base/parallel_for.h"
#include "vgrasp/base/timing.h"
#include "vgrasp/core/classifier.h"
#include "vgrasp/core/grasp_image.h"

namespace vgrasp {

void check_scorer_name(const std::string& n) {
  if (n == "onnx" || n == "oracle-geometric" || n == "oracle-physics") return;
  throw Error("scorer: unknown name '" + n +
              "' (expected onnx, oracle-geometric or oracle-physics)");
}

struct ClassifierScorer::Buffers {
  std::mutex mutex;
  std::vector<std::vector<float>> batch;  // one batch buffer per scoring thread
  std::vector<ImageScratch> scratch;
};

ClassifierScorer::ClassifierScorer(const GraspClassifier& classifier, const GripperGeometry& g,
                                   int batch, int threads)
    : clf_(classifier),
      g_(g),
      batch_(batch),
      threads_(std::max(1, threads)),
      buffers_(std::make_unique<Buffers>()) {
  if (batch <= 0) throw Error("classifier scorer: batch must be positive");
}

ClassifierScorer::~ClassifierScorer() = default;

std::vector<float> ClassifierScorer::score(const std::vector<GraspCandidate>& cands,
                                           const PerceptionResult& res, ScorerStats* stats) const {
  const auto t0 = Clock::now();
  GraspImageParams ip;  // the images the model was trained on: its channels and size
  ip.channels = clf_.channels();
  ip.pixels = clf_.pixels();
  const GraspImageMaker maker(res.mapped_cloud, res.normals, *res.map, g_, ip);
  const size_t per = maker.image_size();
  const int n = static_cast<int>(cands.size());
  std::vector<float> scores(cands.size());
  std::lock_guard<std::mutex> lock(buffers_->mutex);
  Buffers& b = *buffers_;
  // On oneDNN each thread makes and scores its own share in one-thread chunks (no thread waits
  // for the other's images, and no OpenMP team spins between chunks); on OpenCV the threads make
  // each chunk's images, then OpenCV's own threads score it.
  const bool own_threads = clf_.runtime() == ClassifierRuntime::OneDnn && threads_ > 1;
  const int chunk = own_threads ? kOneThreadChunk : batch_;
  const int threads = own_threads ? std::max(1, std::min(threads_, n / chunk)) : 1;
  b.batch.resize(static_cast<size_t>(threads));
  b.scratch.resize(static_cast<size_t>(threads_));
  for (auto& v : b.batch) v.resize(per * static_cast<size_t>(chunk));
  std::vector<double> t_images(static_cast<size_t>(threads), 0.0);
  parallel_blocks(n, threads, [&](int k, int begin, int end) {
    std::vector<float>& batch = b.batch[static_cast<size_t>(k)];
    for (int start = begin; start < end; start += chunk) {
      const int m = std::min(chunk, end - start);
      const auto t = Clock::now();
      auto make = [&](int kk, int i0, int i1) {
        for (int i = i0; i < i1; ++i)
          maker.make_into(cands[static_cast<size_t>(start + i)], batch.data() + i * per,
                          b.scratch[static_cast<size_t>(kk)]);
      };
      if (own_threads)
        make(k, 0, m);
      else  // the images of one chunk over the pipeline's threads, each with its scratch
        parallel_blocks(m, std::min(threads_, m / 8 + 1), make);
      t_images[static_cast<size_t>(k)] += seconds_since(t);
      clf_.score_into(batch.data(), m, chunk, scores.data() + start, own_threads ? k : -1);
    }
  });
  if (stats) {
    stats->scored = n;
    double images = 0;
    for (double t : t_images) images += t;
    stats->seconds_images = images / threads;  // the threads' mean: they run side by side
    stats->seconds_scoring = std::max(0.0, seconds_since(t0) - stats->seconds_images);
  }
  return scores;
}

}  // namespace vgrasp
