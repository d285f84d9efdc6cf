#include "vgrasp/core/classifier.h"

#include <opencv2/core.hpp>
#include <opencv2/core/utils/logger.hpp>
#include <opencv2/dnn.hpp>

#include <cstdio>
#include <filesystem>
#include <mutex>

#include "onednn_net.h"
#include "vgrasp/base/enum_names.h"
#include "vgrasp/base/error.h"
#include "vgrasp/base/random.h"

namespace vgrasp {

namespace {
constexpr EnumName<ClassifierRuntime> kRuntimeNames[] = {{ClassifierRuntime::Auto, "auto"},
                                                         {ClassifierRuntime::OneDnn, "onednn"},
                                                         {ClassifierRuntime::OpenCv, "opencv"}};
}  // namespace

ClassifierRuntime classifier_runtime_from_name(const std::string& n) {
  if (const auto r = enum_from_name(n, kRuntimeNames)) return *r;
  throw Error("classifier runtime: unknown name '" + n + "' (expected " +
              enum_names(kRuntimeNames) + ")");
}

const char* classifier_runtime_name(ClassifierRuntime r) { return enum_name(r, kRuntimeNames); }

namespace {
// A probe batch like grasp images: a fifth of the pixels set, values in [0, 1], fixed seed.
std::vector<float> probe_images(int n, size_t per) {
  Rng rng(20261222, 1);
  std::vector<float> v(static_cast<size_t>(n) * per, 0.f);
  for (float& x : v)
    if (rng.uniform() < 0.2) x = static_cast<float>(rng.uniform());
  return v;
}

}  // namespace

struct GraspClassifier::Impl {
  mutable cv::dnn::Net net;   // forward() is not const in OpenCV
  mutable std::mutex serial;  // OpenCV's net, and oneDNN on the classifier's own threads
  std::unique_ptr<OnednnNet> fast;
  std::string why_not;
  int threads = 1;

  // OpenCV's logits of n images.
  cv::Mat opencv_logits(const float* images, int n, int channels, int pixels) const {
    const int shape[4] = {n, channels, pixels, pixels};
    const cv::Mat blob(4, shape, CV_32F, const_cast<float*>(images));
    net.setInput(blob);
    return net.forward().clone();
  }

  // oneDNN for the model when it runs it and agrees with OpenCV on a probe batch of the scorer's
  // chunk size (32, the size score() then runs), else why not; the kernels are made here, not in
  // the first detection.
  void choose_runtime(int channels, int pixels) {
    fast = OnednnNet::from(net, channels, pixels, why_not);
    if (!fast) {
      why_not = "the model holds " + why_not;
      return;
    }
    constexpr int kProbe = 32;
    const size_t per = static_cast<size_t>(channels) * pixels * pixels;
    const std::vector<float> probe = probe_images(kProbe, per);
    const cv::Mat ref = opencv_logits(probe.data(), kProbe, channels, pixels);
    const int outs = fast->outputs();
    float worst = 0;
    const bool sizes_ok = ref.total() == static_cast<size_t>(kProbe) * outs;
    std::vector<float> got(static_cast<size_t>(kProbe) * outs);
    if (sizes_ok) {
      const float* r = ref.ptr<float>();
      // The batch of 32 on the classifier's threads, and the scorer's one-thread chunk.
      for (const int rows : {kProbe, kOneThreadChunk}) {
        if (rows == kProbe)
          fast->forward(probe.data(), rows, got.data(), threads, -1);
        else
          fast->forward(probe.data(), rows, got.data(), 1, 0);
        for (size_t i = 0; i < static_cast<size_t>(rows) * outs; ++i)
          worst = std::max(worst, std::abs(got[i] - r[i]) / std::max(1.f, std::abs(r[i])));
      }
    }
    if (!sizes_ok || !(worst <= kRuntimeTolerance)) {
      char buf[160];
      std::snprintf(buf, sizeof buf,
                    "oneDNN's logits differ from OpenCV's by %.3g (tolerance %.3g)",
                    static_cast<double>(worst), static_cast<double>(kRuntimeTolerance));
      why_not = buf;
      fast.reset();
    }
  }
};

GraspClassifier::GraspClassifier(const std::string& path, int channels, int pixels, int threads,
                                 ClassifierRuntime runtime)
    : impl_(std::make_unique<Impl>()), path_(path), channels_(channels), pixels_(pixels) {
  if (!std::filesystem::exists(path))
    throw Error(path + ": classifier model not found (expected an ONNX file)");
  try {
    impl_->net = cv::dnn::readNetFromONNX(path);
  } catch (const cv::Exception& e) {
    throw Error(path + ": not a readable ONNX model (" + std::string(e.err) + ")");
  }
  if (impl_->net.empty()) throw Error(path + ": not a readable ONNX model");
  impl_->net.setPreferableBackend(cv::dnn::DNN_BACKEND_OPENCV);
  impl_->net.setPreferableTarget(cv::dnn::DNN_TARGET_CPU);
  cv::setNumThreads(std::max(1, threads));
  // Check the shapes now, not at the first trial: one all-zero image must give [1, 2].
  const int shape[4] = {1, channels, pixels, pixels};
  cv::Mat probe(4, shape, CV_32F, cv::Scalar(0));
  cv::Mat out;
  try {
    impl_->net.setInput(probe);
    out = impl_->net.forward();
  } catch (const cv::Exception& e) {
    throw Error(path + ": model does not accept grasp images of " + std::to_string(channels) +
                " x " + std::to_string(pixels) + " x " + std::to_string(pixels) + " (" +
                std::string(e.err) + ")");
  }
  if (out.total() != 2)
    throw Error(path + ": model output has " + std::to_string(out.total()) +
                " values per image (expected 2 logits)");
  impl_->threads = std::max(1, threads);
  if (runtime == ClassifierRuntime::OpenCv) {
    impl_->why_not = "OpenCV asked for";
    return;
  }
  impl_->choose_runtime(channels, pixels);
  if (runtime == ClassifierRuntime::OneDnn && !impl_->fast)
    throw Error(path + ": oneDNN cannot run this model: " + impl_->why_not);
}

GraspClassifier::~GraspClassifier() = default;

ClassifierRuntime GraspClassifier::runtime() const {
  return impl_->fast ? ClassifierRuntime::OneDnn : ClassifierRuntime::OpenCv;
}

const std::string& GraspClassifier::why_not_onednn() const { return impl_->why_not; }

ClassifierInput classifier_input(const std::string& path, int pixels) {
  std::string why;
  // The wrong guesses are expected: OpenCV's own error log of each would read as a failure.
  struct QuietOpenCv {
    cv::utils::logging::LogLevel was =
        cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT);
    ~QuietOpenCv() { cv::utils::logging::setLogLevel(was); }
  } quiet;
  const ClassifierInput tries[] = {{15, pixels}, {17, pixels}, {3, pixels}, {4, kPointListSide}};
  for (const ClassifierInput& t : tries) {
    try {
      GraspClassifier probe(path, t.channels, t.pixels, 1, ClassifierRuntime::OpenCv);
      return t;
    } catch (const Error& e) {
      why = e.what();
      // A missing or unreadable file is that, whatever the channels.
      if (why.find("does not accept") == std::string::npos) throw;
    }
  }
  throw Error(path +
              ": model takes none of the grasp images vgrasp makes (15, 17 or 3 channels of " +
              std::to_string(pixels) + " x " + std::to_string(pixels) + ", or 4 channels of " +
              std::to_string(kPointListSide) + " x " + std::to_string(kPointListSide) + " points)");
}

void GraspClassifier::score_into(float* images, int n, int rows, float* scores, int slot) const {
  if (n <= 0) return;
  if (n > rows)
    throw Error(path_ + ": " + std::to_string(n) + " images in a batch of " + std::to_string(rows));
  const size_t per = static_cast<size_t>(channels_) * pixels_ * pixels_;
  cv::Mat out;
  const float* o = nullptr;
  std::vector<float> logits;
  if (impl_->fast) {
    std::fill(images + static_cast<size_t>(n) * per, images + static_cast<size_t>(rows) * per, 0.f);
    logits.resize(2 * static_cast<size_t>(rows));
    if (slot >= 0) {
      impl_->fast->forward(images, rows, logits.data(), 1, slot);
    } else {
      std::lock_guard<std::mutex> lock(impl_->serial);
      impl_->fast->forward(images, rows, logits.data(), impl_->threads, -1);
    }
    o = logits.data();
  } else {
    std::lock_guard<std::mutex> lock(impl_->serial);
    out = impl_->opencv_logits(images, n, channels_, pixels_);
    o = out.ptr<float>();
  }
  for (int i = 0; i < n; ++i) scores[i] = logits_to_score(o[2 * i], o[2 * i + 1]);
}

std::vector<float> GraspClassifier::score(const std::vector<GraspImage>& images, int batch) const {
  std::vector<float> scores(images.size());
  const size_t per = static_cast<size_t>(channels_) * pixels_ * pixels_;
  const size_t rows = std::min(images.size(), static_cast<size_t>(batch));
  std::vector<float> blob(per * static_cast<size_t>(batch));
  for (size_t start = 0; start < images.size(); start += rows) {
    const size_t n = std::min(images.size() - start, rows);
    for (size_t i = 0; i < n; ++i) {
      const GraspImage& im = images[start + i];
      if (im.channels != channels_ || im.pixels != pixels_)
        throw Error(path_ + ": grasp image of " + std::to_string(im.channels) + " x " +
                    std::to_string(im.pixels) + " px does not match the model's " +
                    std::to_string(channels_) + " x " + std::to_string(pixels_));
      std::copy(im.data.begin(), im.data.end(), blob.data() + i * per);
    }
    score_into(blob.data(), static_cast<int>(n), batch, scores.data() + start);
  }
  return scores;
}

}  // namespace vgrasp
