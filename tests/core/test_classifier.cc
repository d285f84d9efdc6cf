// The classifier's load-time checks and its score mapping. (Inference against PyTorch's scores on
// a fixed batch needs a trained model and arrives with the training script.)
#include <gtest/gtest.h>

#include <cmath>

#include <filesystem>
#include <fstream>

#include "../test_support.h"
#include "vgrasp/base/error.h"
#include "vgrasp/core/classifier.h"

using namespace vgrasp;

namespace {
std::string error_of(const std::string& path) {
  try {
    GraspClassifier c(path, 15, 60);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(Classifier, AMissingModelIsOneClearErrorNamingTheFile) {
  const std::string msg = error_of("/nonexistent/lenet.onnx");
  EXPECT_NE(msg.find("/nonexistent/lenet.onnx"), std::string::npos) << msg;
  EXPECT_NE(msg.find("not found"), std::string::npos) << msg;
}

TEST(Classifier, ACorruptModelIsOneClearErrorAtLoadTime) {
  const auto path = (vgrasp::test::temp_dir() / "vgrasp_corrupt.onnx").string();
  std::ofstream(path, std::ios::binary) << "this is not a protobuf \x01\x02\x03 model";
  const std::string msg = error_of(path);
  EXPECT_NE(msg.find(path), std::string::npos) << msg;
  EXPECT_NE(msg.find("ONNX"), std::string::npos) << msg;
}

TEST(Classifier, LogitsMapToAScoreInMinusOneToOne) {
  EXPECT_FLOAT_EQ(logits_to_score(0.f, 0.f), 0.f);
  // softmax difference p1 - p0 = tanh((l1 - l0) / 2), by hand for l1 - l0 = 2: (e^2 - 1) / (e^2 +
  // 1).
  EXPECT_NEAR(logits_to_score(1.f, 3.f), (std::exp(2.0) - 1) / (std::exp(2.0) + 1), 1e-6);
  EXPECT_LT(logits_to_score(3.f, 1.f), 0.f);
  EXPECT_LE(logits_to_score(-100.f, 100.f), 1.f);
  EXPECT_GE(logits_to_score(100.f, -100.f), -1.f);
}

TEST(Classifier, TheShippedModelLoadsForTheDescriptorAndScoresInRange) {
  const std::string path = std::string(VGRASP_SOURCE_DIR) + "/models/classifier/lenet_15ch.onnx";
  const GraspClassifier c(path, 15, 60);
  GraspImage blank, ramp;
  blank.channels = ramp.channels = 15;
  blank.pixels = ramp.pixels = 60;
  blank.data.assign(15 * 3600, 0.f);
  for (int i = 0; i < 15 * 3600; ++i) ramp.data.push_back(static_cast<float>(i % 60) / 59.f);
  const auto s = c.score({blank, ramp, blank});
  ASSERT_EQ(s.size(), 3u);
  for (float v : s) EXPECT_TRUE(v >= -1.f && v <= 1.f);
  EXPECT_EQ(s[0], s[2]);  // same input, same score
  // The range alone cannot fail (the score is a tanh). The network must see its input — a blank
  // and a ramp image score differently — and score each image alone as in a batch (a layout or
  // batching mistake breaks one of these; the values themselves are checked against PyTorch in
  // tests/sim/test_classifier_end_to_end.cc).
  EXPECT_GT(std::abs(s[0] - s[1]), 1e-4f);
  const auto alone = c.score({ramp});
  ASSERT_EQ(alone.size(), 1u);
  EXPECT_NEAR(alone[0], s[1], 1e-5f);
  EXPECT_THROW(GraspClassifier(path, 3, 60), Error);
}

// The experiment runs whichever model it is given: the channels come from the model, so the
// paper's 15-channel LeNet reads as 15, the shipped one as 17, the PointNet as point lists, and a
// file that is no model is still the file's error.
TEST(Classifier, TheChannelsAModelTakesAreReadFromIt) {
  const std::string path = std::string(VGRASP_SOURCE_DIR) + "/models/classifier/lenet_15ch.onnx";
  EXPECT_EQ(classifier_input(path, 60).channels, 15);
  EXPECT_EQ(classifier_input(path, 60).pixels, 60);
  // The shipped model takes the 17-channel images (grasp_image.h).
  EXPECT_EQ(classifier_input(std::string(VGRASP_SOURCE_DIR) + "/models/classifier/lenet_17ch.onnx")
                .channels,
            17);
  // The PointNet takes the point lists: 4 channels of kPointListSide.
  const ClassifierInput points =
      classifier_input(std::string(VGRASP_SOURCE_DIR) + "/models/classifier/pointnet_4ch.onnx");
  EXPECT_EQ(points.channels, 4);
  EXPECT_EQ(points.pixels, kPointListSide);
  try {
    classifier_input("/nonexistent/lenet.onnx", 60);
    ADD_FAILURE() << "no error for a missing model";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("not found"), std::string::npos) << e.what();
  }
  // 30 x 30 images fit no LeNet trained on 60 x 60 (its first dense layer's size differs).
  EXPECT_THROW(classifier_input(path, 30), Error);
}

// The runtime: the LeNet runs on oneDNN by default; a model oneDNN cannot run (the PointNet's
// input scaling is an elementwise Power layer) runs on OpenCV, or is an error naming the file when
// oneDNN is asked for; an unknown runtime name is an error listing the names.
TEST(Classifier, EachModelRunsOnTheRuntimeThatCanRunItAndSaysWhy) {
  const std::string dir = std::string(VGRASP_SOURCE_DIR) + "/models/classifier/";
  const GraspClassifier lenet(dir + "lenet_17ch.onnx", 17, 60, 1);
  EXPECT_EQ(lenet.runtime(), ClassifierRuntime::OneDnn) << lenet.why_not_onednn();
  const GraspClassifier points(dir + "pointnet_4ch.onnx", 4, kPointListSide, 1);
  EXPECT_EQ(points.runtime(), ClassifierRuntime::OpenCv);
  EXPECT_NE(points.why_not_onednn().find("Power"), std::string::npos) << points.why_not_onednn();
  try {
    GraspClassifier forced(dir + "pointnet_4ch.onnx", 4, kPointListSide, 1,
                           ClassifierRuntime::OneDnn);
    ADD_FAILURE() << "oneDNN accepted a model it cannot run";
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("pointnet_4ch.onnx"), std::string::npos) << m;
    EXPECT_NE(m.find("oneDNN"), std::string::npos) << m;
  }
  EXPECT_EQ(classifier_runtime_from_name("opencv"), ClassifierRuntime::OpenCv);
  try {
    classifier_runtime_from_name("cuda");
    ADD_FAILURE() << "an unknown runtime name was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("onednn"), std::string::npos) << e.what();
  }
}
