#include "vgrasp/core/detector.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>
#include <thread>

#include "vgrasp/core/error.h"
#include "vgrasp/core/grasp_image.h"

namespace vgrasp {

namespace {
using clk = std::chrono::steady_clock;
double since(clk::time_point t) { return std::chrono::duration<double>(clk::now() - t).count(); }
}  // namespace

DetectorKind detector_from_name(const std::string& n) {
  if (n == "vcloud") return DetectorKind::VCloud;
  if (n == "gpd") return DetectorKind::Gpd;
  if (n == "gpd-heuristic") return DetectorKind::GpdHeuristic;
  throw Error("detector: unknown name '" + n + "' (expected vcloud, gpd or gpd-heuristic)");
}

const char* detector_name(DetectorKind k) {
  switch (k) {
    case DetectorKind::VCloud:
      return "vcloud";
    case DetectorKind::Gpd:
      return "gpd";
    case DetectorKind::GpdHeuristic:
      return "gpd-heuristic";
  }
  return "?";
}

void DetectorParams::validate() const {
  perception.validate();
  weights.validate();
  if (!(pregrasp >= 0 && pregrasp < 0.5)) throw Error("detector: pregrasp must be in [0, 0.5) m");
  if (!(joint_limit_margin >= 0 && joint_limit_margin < 1))
    throw Error("detector: joint_limit_margin must be in [0, 1) rad");
  if (batch <= 0) throw Error("detector: batch must be positive");
}

Detector::Detector(DetectorKind kind, const DetectorParams& p, const GraspClassifier& classifier)
    : kind_(kind), p_(p), clf_(classifier) {
  p_.perception.apply_visibility_filters = kind == DetectorKind::VCloud;
  p_.validate();
}

Detection Detector::detect(const std::vector<Frame>& frames, const Kinematics& kin,
                           const JointVector& current, Rng& rng,
                           const BackgroundModel* background) const {
  const auto t0 = clk::now();
  Detection out;
  DetectionStages& st = out.stages;
  PerceptionParams pp = p_.perception;
  pp.candidates.background = background;
  PerceptionResult res = perceive(frames, pp, rng);
  out.perception = res.report;
  st.seconds_perception = since(t0);
  st.candidates = static_cast<int>(res.candidates.size());
  st.after_filters = static_cast<int>(res.survivors.size());
  auto finish = [&](const char* lost) {
    st.lost_at = lost;
    st.seconds_total = since(t0);
    return out;
  };
  if (res.candidates.empty()) return finish("candidates");
  if (res.survivors.empty()) return finish("visibility filters");

  // Step VI: grasp images and the classifier; keep scores > 0 (paper §2.1 VI).
  auto t = clk::now();
  const GripperGeometry& g = p_.perception.gripper;
  const GraspImageMaker maker(res.mapped_cloud, res.normals, *res.map, g, {});
  std::vector<GraspImage> images(res.survivors.size());
  {
    // Images are independent: split them over the pipeline's threads.
    const int nt = std::max(1, std::min<int>(p_.threads, static_cast<int>(images.size() / 16 + 1)));
    std::vector<std::thread> pool;
    for (int t = 0; t < nt; ++t)
      pool.emplace_back([&, t] {
        for (size_t i = static_cast<size_t>(t); i < images.size(); i += static_cast<size_t>(nt))
          images[i] = maker.make(res.survivors[i]);
      });
    for (auto& th : pool) th.join();
  }
  st.seconds_images = since(t);
  t = clk::now();
  const std::vector<float> scores = clf_.score(images, p_.batch);
  st.seconds_classifier = since(t);
  std::vector<GraspCandidate> good;
  for (size_t i = 0; i < res.survivors.size(); ++i)
    if (scores[i] > 0.f) {
      good.push_back(res.survivors[i]);
      good.back().score = scores[i];
    }
  st.classified_good = static_cast<int>(good.size());
  if (good.empty()) {
    st.seconds_total = since(t0);
    return finish("classifier");
  }

  // Step VII: feasibility (fingertips above the table, IK of grasp and pre-grasp away from the
  // joint limits), then the detector's ranking.
  t = clk::now();
  const JointVector lo = kin.lower(), hi = kin.upper();
  auto feasible = [&](const GraspCandidate& c) -> std::optional<GraspIk> {
    for (double side : {-0.5, 0.5}) {
      const Eigen::Vector3d tip =
          c.T_world_hand * Eigen::Vector3d(g.depth, side * g.max_aperture, 0);
      if (tip.z() < p_.min_tip_height) return std::nullopt;
    }
    auto ik = solve_grasp_ik(kin, c.T_world_hand, current);
    if (!ik) return std::nullopt;
    for (int j = 0; j < 6; ++j)
      if (ik->q[j] < lo[j] + p_.joint_limit_margin || ik->q[j] > hi[j] - p_.joint_limit_margin)
        return std::nullopt;
    // The executor comes in along the approach from the pre-grasp pose and lifts straight up
    // after closing: both lines must be followable without changing IK branch.
    const Eigen::Vector3d approach = ik->T_world_hand.linear().col(0);
    if (!line_ik(kin, ik->T_world_hand, -p_.pregrasp * approach, ik->q)) return std::nullopt;
    if (!line_ik(kin, ik->T_world_hand, Eigen::Vector3d(0, 0, p_.lift), ik->q)) return std::nullopt;
    return ik;
  };
  auto select = [&](const GraspCandidate& c, const GraspIk& ik, double value, CostTerms terms) {
    SelectedGrasp s;
    s.candidate = c;
    s.candidate.T_world_hand = ik.T_world_hand;
    s.q = ik.q;
    s.value = value;
    s.terms = terms;
    out.best = s;
  };

  if (kind_ == DetectorKind::Gpd) {
    // The reference method: the best classifier score that the arm can reach.
    std::vector<size_t> order(good.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(),
                     [&](size_t a, size_t b) { return good[a].score > good[b].score; });
    for (size_t i : order) {
      const auto ik = feasible(good[i]);
      if (!ik) continue;
      ++st.reachable;
      select(good[i], *ik, good[i].score, {good[i].visibility, good[i].score, 0, 0});
      break;
    }
  } else {
    std::vector<GraspCandidate> ok;
    std::vector<GraspIk> iks;
    for (const auto& c : good)
      if (const auto ik = feasible(c)) {
        ok.push_back(c);
        iks.push_back(*ik);
      }
    st.reachable = static_cast<int>(ok.size());
    if (!ok.empty()) {
      std::vector<double> value;
      std::vector<CostTerms> terms(ok.size());
      if (kind_ == DetectorKind::VCloud) {
        for (size_t i = 0; i < ok.size(); ++i) {
          const Eigen::Vector3d approach = iks[i].T_world_hand.linear().col(0);
          terms[i] = {ok[i].visibility, ok[i].score,
                      directional_manipulability(kin.jacobian(iks[i].q), approach),
                      arm_config_similarity(iks[i].q, current)};
        }
        value = cost_function(terms, p_.weights);
      } else {
        std::vector<HeuristicTerms> h(ok.size());
        for (size_t i = 0; i < ok.size(); ++i)
          h[i] = {ok[i].centre(g).z(), iks[i].T_world_hand.linear()(2, 0), ok[i].width,
                  joint_distance(iks[i].q, current)};
        value = thesis_heuristic(h, p_.heuristic);
      }
      const size_t b =
          static_cast<size_t>(std::max_element(value.begin(), value.end()) - value.begin());
      select(ok[b], iks[b], value[b], terms[b]);
    }
  }
  st.seconds_selection = since(t);
  if (!out.best) return finish("reachability");
  return finish("");
}

}  // namespace vgrasp
