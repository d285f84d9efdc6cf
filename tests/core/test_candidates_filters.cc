// Steps IV and V on synthetic scenes: candidates on a known box are antipodal and collision-free;
// a candidate whose finger reaches into space no camera saw is removed.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "synthetic.h"
#include "vgrasp/base/error.h"
#include "vgrasp/base/random.h"
#include "vgrasp/core/candidates.h"
#include "vgrasp/core/grasp_image.h"
#include "vgrasp/core/occupancy_map.h"
#include "vgrasp/core/vcloud.h"
#include "vgrasp/core/visibility_filter.h"

using namespace vgrasp;
using synthetic::Box;

namespace {

struct Scene {
  Workspace ws{{-0.2, -0.2, -0.01}, {0.2, 0.2, 0.25}};
  GripperGeometry g;
  std::unique_ptr<OccupancyMap> map;
  Cloud cloud;
  std::vector<Eigen::Vector3d> views;
  Scene(const std::vector<Box>& boxes, const std::vector<Eigen::Isometry3d>& cams) {
    map = std::make_unique<OccupancyMap>(MapParams{}, ws);
    const VCloudParams vp;
    const Patterns pats = make_patterns(vp.r, vp.l);
    for (const auto& T : cams) {
      map->insert_frame(synthetic::render(T, boxes, true, 480, 360, 380.0), pats, vp.d);
      views.push_back(T.translation());
    }
    cloud = map->mapped_cloud();
  }
};

// A 4 x 4 x 6 cm box, narrow enough for the KG-2 across any pair of side faces.
const Box kBox{{-0.02, -0.02, 0.0}, {0.02, 0.02, 0.06}};

// The grasp image of `c` in a scene seen by both rig cameras, with its normals from step IV's
// estimate.
GraspImage rig_image(const std::vector<Box>& boxes, const GraspCandidate& c,
                     const GraspImageParams& ip) {
  Scene s(boxes, {synthetic::rig_camera(0), synthetic::rig_camera(1)});
  CandidateParams cp;
  cp.num_candidates = 50;
  Rng rng(1);
  std::vector<Eigen::Vector3f> normals;
  generate_candidates(s.cloud, *s.map, s.views, s.g, cp, rng, nullptr, &normals);
  return GraspImageMaker(s.cloud, normals, *s.map, s.g, ip).make(c);
}

}  // namespace

TEST(HandCheck, FingersPalmAndClosingRegionByHand) {
  GripperGeometry g;  // aperture 85 mm, finger 12 mm, depth 60 mm, height 18 mm
  EXPECT_FALSE(check_hand({{0.03f, 0.0f, 0.0f}}, g, 0.03).collides);
  EXPECT_EQ(check_hand({{0.03f, 0.0f, 0.0f}}, g, 0.03).closing, 1);
  EXPECT_TRUE(check_hand({{0.03f, 0.045f, 0.0f}}, g, 0.03).collides);    // inside finger 2
  EXPECT_TRUE(check_hand({{-0.01f, 0.0f, 0.0f}}, g, 0.03).collides);     // behind the palm
  EXPECT_FALSE(check_hand({{0.03f, 0.045f, 0.02f}}, g, 0.03).collides);  // above the finger
  EXPECT_FALSE(check_hand({{0.07f, 0.045f, 0.0f}}, g, 0.03).collides);   // beyond the tips
}

TEST(Candidates, OnAKnownBoxTheyAreAntipodalAndCollisionFree) {
  Scene s({kBox}, {synthetic::rig_camera(0), synthetic::rig_camera(1)});
  CandidateParams p;
  p.num_candidates = 2400;  // 300 samples x 8 orientations
  Rng rng(5);
  CandidateStats st;
  const auto cands = generate_candidates(s.cloud, *s.map, s.views, s.g, p, rng, &st);
  EXPECT_EQ(st.frames_estimated, 300);
  EXPECT_EQ(st.hands_evaluated, 2400);
  ASSERT_GT(cands.size(), 20u);
  int on_box = 0, antipodal = 0, aligned = 0;
  for (const auto& c : cands) {
    // None collides with the mapped cloud (checked independently of the search's point slab).
    std::vector<Eigen::Vector3f> pts;
    const Eigen::Isometry3d T_hand_world = c.T_world_hand.inverse();
    for (const auto& q : s.cloud.points)
      pts.push_back((T_hand_world * q.cast<double>()).cast<float>());
    const HandCheck h = check_hand(pts, s.g, p.palm_thickness);
    EXPECT_FALSE(h.collides);
    EXPECT_GE(h.closing, p.min_closing_points);
    EXPECT_TRUE(c.T_world_hand.linear().isUnitary(1e-6));
    // GPD keeps every collision-free hand (the classifier judges them). Those its geometric test
    // labels antipodal must close across a pair of opposite box faces — the closing axis along a
    // face normal within the 20° cone — on the box's 4 cm width (sideways) or its 6 cm height.
    ++on_box;
    if (!c.antipodal) continue;
    ++antipodal;
    const Eigen::Vector3d y = c.T_world_hand.linear().col(1);
    const double best = std::max({std::fabs(y.x()), std::fabs(y.y()), std::fabs(y.z())});
    EXPECT_GT(best, std::cos(20.0 * M_PI / 180)) << "closing axis " << y.transpose();
    // Closing within 5° of a horizontal face normal: the width is the box's 4 cm.
    if (best > std::cos(5.0 * M_PI / 180) && std::fabs(y.z()) < 0.1) {
      ++aligned;
      EXPECT_NEAR(c.width, 0.04, 0.007) << "closing " << y.transpose();
    }
  }
  EXPECT_GT(antipodal, 10);
  EXPECT_GT(aligned, 3);
  EXPECT_LT(antipodal, on_box);  // the label discriminates: diagonal pinches are not antipodal
}

TEST(Candidates, SameSeedSameCandidatesWhateverTheThreads) {
  Scene s({kBox}, {synthetic::rig_camera(0)});
  CandidateParams p1, p2;
  p1.num_candidates = p2.num_candidates = 1600;
  p1.threads = 1;
  p2.threads = 2;
  Rng a(9), b(9);
  const auto c1 = generate_candidates(s.cloud, *s.map, s.views, s.g, p1, a);
  const auto c2 = generate_candidates(s.cloud, *s.map, s.views, s.g, p2, b);
  ASSERT_GT(c1.size(), 20u);  // an empty generator would pass the comparison below
  ASSERT_EQ(c1.size(), c2.size());
  for (size_t i = 0; i < c1.size(); ++i)
    EXPECT_TRUE(c1[i].T_world_hand.isApprox(c2[i].T_world_hand, 0.0));
}

TEST(VisibilityFilter, AFingerInTheOccludedRegionIsRemoved) {
  // A 4 x 4 x 12 cm box and one camera on the +x side, 0.45 m up: behind the box's -x face,
  // everything below ~10 cm is hidden (by hand: the ray to (-0.0485, 0, z) meets the box for
  // z < 0.103).
  const Box tall{{-0.02, -0.02, 0.0}, {0.02, 0.02, 0.12}};
  const Eigen::Isometry3d cam = synthetic::look_at({0.55, 0.0, 0.45}, {0, 0, 0.04});
  Scene s({tall}, {cam});
  const GripperGeometry& g = s.g;
  auto hand = [](const Eigen::Vector3d& x, const Eigen::Vector3d& y, const Eigen::Vector3d& palm) {
    GraspCandidate c;
    c.T_world_hand.linear().col(0) = x;
    c.T_world_hand.linear().col(1) = y;
    c.T_world_hand.linear().col(2) = x.cross(y);
    c.T_world_hand.translation() = palm;
    return c;
  };
  // From the +y side at 6 cm height, closing along x: finger 1 goes behind the box.
  const GraspCandidate side = hand({0, -1, 0}, {1, 0, 0}, {0, 0.03, 0.06});
  // From above, closing along y: both fingers beside the box's top, in view.
  const GraspCandidate top = hand({0, 0, -1}, {0, 1, 0}, {0, 0, 0.12 + g.depth - 0.03});
  const KeyPoints ks = key_points(side, g);
  ASSERT_NEAR(ks.finger1.x(), -(g.max_aperture / 2 + g.finger_width / 2), 1e-9);
  EXPECT_EQ(s.map->state(ks.finger1.cast<float>()), OccupancyMap::State::Unknown);
  EXPECT_NE(check_key_points(side, *s.map, g), KeyPointVerdict::Pass);
  const GraspImages is = grasp_images(side, *s.map, g), it = grasp_images(top, *s.map, g);
  EXPECT_GT(is.n_gripper, 0);
  EXPECT_LT(is.visibility(), 0.9);
  EXPECT_GT(it.visibility(), is.visibility());
  FilterReport rep;
  const auto kept = filter_by_visibility({side, top}, *s.map, g, VisibilityParams{}, &rep);
  EXPECT_EQ(rep.input, 2);
  // The top grasp is kept and the side grasp removed (a filter that removed both would pass a
  // loop over what it kept).
  ASSERT_EQ(kept.size(), 1u);
  EXPECT_TRUE(kept[0].T_world_hand.isApprox(top.T_world_hand));
  EXPECT_EQ(rep.removed_palm_not_visible + rep.removed_palm_too_close + rep.removed_finger +
                rep.removed_visibility + rep.output,
            2);
}

TEST(VisibilityFilter, ThePalmSeenByTheCameraPassesOnlyWithTheLineOfSightExtension) {
  // The 4 x 4 x 12 cm box, one camera on the +x side. A top-down hand over the box's top face:
  // its palm key point sits 2.8 cm behind the hand origin, 7.8 cm above the top (z = 0.198). By
  // hand, the nearest surface point (a top corner, (0.02, 0.02, 0.12)) is 8.3 cm away, more than
  // l = 7 cm, so no v-cloud point can cover it; the camera's ray to it runs above the box.
  const Box tall{{-0.02, -0.02, 0.0}, {0.02, 0.02, 0.12}};
  const Eigen::Isometry3d cam = synthetic::look_at({0.55, 0.0, 0.45}, {0, 0, 0.04});
  Scene s({tall}, {cam});
  const std::vector<Frame> frames{synthetic::render(cam, {tall}, true, 480, 360, 380.0)};
  const GripperGeometry& g = s.g;
  GraspCandidate top;
  top.T_world_hand.linear().col(0) = Eigen::Vector3d(0, 0, -1);
  top.T_world_hand.linear().col(1) = Eigen::Vector3d(0, 1, 0);
  top.T_world_hand.linear().col(2) = Eigen::Vector3d(1, 0, 0);
  top.T_world_hand.translation() = Eigen::Vector3d(0, 0, 0.12 + g.depth - 0.01);
  const KeyPoints k = key_points(top, g);
  ASSERT_NEAR(k.palm.z(), 0.198, 1e-9);
  EXPECT_GT((k.palm - Eigen::Vector3d(0.02, 0.02, 0.12)).norm(), VCloudParams{}.l);
  EXPECT_EQ(s.map->state(k.palm.cast<float>()), OccupancyMap::State::Unknown);
  EXPECT_TRUE(seen_free(frames, k.palm, 0.01));
  EXPECT_EQ(check_key_points(top, *s.map, g), KeyPointVerdict::PalmNotVisible);
  // With the extension the palm passes and the finger test, unchanged, decides: the finger key
  // points (y = +-4.85 cm, 2 cm above the top) lie off the planes of the top edges' disk
  // patterns, which contain the camera rays, and 3.5 cm off the top face's short lines.
  EXPECT_EQ(check_key_points(top, *s.map, g, &frames, 0.01), KeyPointVerdict::FingerNotVisible);
  // Behind the box from the camera (the ray to (-0.1, 0, 0.03) crosses the box's +x face at
  // z = 0.108 < 0.12) and outside the image: not seen.
  EXPECT_FALSE(seen_free(frames, Eigen::Vector3d(-0.1, 0, 0.03), 0.01));
  EXPECT_FALSE(seen_free(frames, Eigen::Vector3d(0, 2.0, 0.03), 0.01));
  // A point on the top face itself is not in front of the measured depth by the margin.
  EXPECT_FALSE(seen_free(frames, Eigen::Vector3d(0, 0, 0.12), 0.01));
  // Through the filter: the palm test removes it under the paper's rule only; without the frames
  // the extension is an error, not a silent fall-back.
  VisibilityParams paper, sight;
  sight.palm_line_of_sight = true;
  FilterReport a, b;
  filter_by_visibility({top}, *s.map, g, paper, &a);
  filter_by_visibility({top}, *s.map, g, sight, &b, 1, &frames);
  EXPECT_EQ(a.removed_palm_not_visible, 1);
  EXPECT_EQ(b.removed_palm_not_visible, 0);
  EXPECT_EQ(b.removed_finger, 1);
  EXPECT_THROW(filter_by_visibility({top}, *s.map, g, sight), Error);
}

TEST(VisibilityFilter, GraspImagesShowTheObjectBetweenTheFingers) {
  Scene s({kBox}, {synthetic::rig_camera(0), synthetic::rig_camera(1)});
  GraspCandidate c;
  const Eigen::Vector3d x(0, 0, -1), y(0, 1, 0);
  c.T_world_hand.linear().col(0) = x;
  c.T_world_hand.linear().col(1) = y;
  c.T_world_hand.linear().col(2) = x.cross(y);
  c.T_world_hand.translation() = Eigen::Vector3d(0, 0, 0.06 + s.g.depth - 0.03);
  const GraspImages im = grasp_images(c, *s.map, s.g);
  // The box (4 cm) spans the middle columns of the 60-pixel, 109 mm wide image: about 22 columns,
  // only in the rows below the box top (the last 30 mm of the 60 mm fingers: rows 30..59).
  const int N = im.size;
  int cols_lo = N, cols_hi = -1, rows_lo = N;
  for (int r = 0; r < N; ++r)
    for (int col = 0; col < N; ++col)
      if (im.object[r * N + col]) {
        cols_lo = std::min(cols_lo, col);
        cols_hi = std::max(cols_hi, col);
        rows_lo = std::min(rows_lo, r);
      }
  const double px = s.g.outer_diameter() / N;
  EXPECT_NEAR((cols_hi - cols_lo + 1) * px, 0.04, 0.008);
  EXPECT_NEAR(rows_lo * s.g.depth / N, 0.03, 0.005);
  // Nothing swept overlaps the object, and the swept area is on both sides of it.
  for (int i = 0; i < N * N; ++i) EXPECT_FALSE(im.gripper[i] && im.object[i]);
  EXPECT_TRUE(im.gripper[30 * N + 2] && im.gripper[30 * N + N - 3]);
}

TEST(GraspImage, AKnownBoxAtAKnownPoseGivesTheExpectedPattern) {
  Scene s({kBox}, {synthetic::rig_camera(0), synthetic::rig_camera(1)});
  CandidateParams p;
  p.num_candidates = 400;
  Rng rng(1);
  std::vector<Eigen::Vector3f> normals;
  generate_candidates(s.cloud, *s.map, s.views, s.g, p, rng, nullptr, &normals);
  ASSERT_EQ(normals.size(), s.cloud.size());
  // A top-down hand over the 4 x 4 x 6 cm box, closing along world y, fingertips 3 cm below the
  // box top: in the hand frame the box top is the plane x = depth - 0.03 = 0.03 m.
  GraspCandidate c;
  c.T_world_hand.linear().col(0) = Eigen::Vector3d(0, 0, -1);
  c.T_world_hand.linear().col(1) = Eigen::Vector3d(0, 1, 0);
  c.T_world_hand.linear().col(2) = Eigen::Vector3d(-1, 0, 0);
  c.T_world_hand.translation() = Eigen::Vector3d(0, 0, 0.06 + s.g.depth - 0.03);
  const GraspImageMaker maker(s.cloud, normals, *s.map, s.g);
  const GraspImage im = maker.make(c);
  ASSERT_EQ(im.channels, 15);
  ASSERT_EQ(im.pixels, 60);
  const int N = 60;
  const double px_y = s.g.outer_diameter() / N, px_x = s.g.depth / N;
  // P1 (approach x closing): occupied pixels = the box's 4 cm across the closing direction, from
  // the top face (row 30) to the fingertips (row 59).
  int c_lo = N, c_hi = -1, r_lo = N;
  for (int row = 0; row < N; ++row)
    for (int col = 0; col < N; ++col)
      if (im.at(0, row, col) + im.at(1, row, col) + im.at(2, row, col) > 0) {
        c_lo = std::min(c_lo, col);
        c_hi = std::max(c_hi, col);
        r_lo = std::min(r_lo, row);
      }
  // Normals away from the box edges (PCA over 1 cm blends the faces within 1 cm of an edge).
  double top_nx = 0, side_ny = 0;
  int top_n = 0, side_n = 0;
  for (int col = c_lo + 7; col <= c_hi - 7; ++col)
    for (int row = r_lo; row <= r_lo + 2; ++row)
      if (im.at(0, row, col) > 0) {
        top_nx += im.at(0, row, col);
        ++top_n;
      }
  for (int row = r_lo + 8; row < N - 2; ++row)
    for (int col : {c_lo, c_hi})
      if (im.at(1, row, col) > 0) {
        side_ny += im.at(1, row, col);
        ++side_n;
      }
  EXPECT_NEAR((c_hi - c_lo + 1) * px_y, 0.04, 0.008);
  EXPECT_NEAR(r_lo * px_x, 0.03, 0.004);
  // The top face's normal is the approach axis; the side faces' normals are the closing axis.
  ASSERT_GE(top_n, 3);
  EXPECT_GT(top_nx / top_n, 0.8);
  ASSERT_GT(side_n, 5);
  EXPECT_GT(side_ny / side_n, 0.8);
  // The inside of the box is unknown space: P1's shadow channel is set between the side faces
  // below the top, and empty above the top (seen free space).
  EXPECT_EQ(s.map->state(Eigen::Vector3f(0.f, 0.f, 0.045f)), OccupancyMap::State::Unknown);
  EXPECT_GT(im.at(4, 45, N / 2), 0.f);
  EXPECT_EQ(im.at(4, 10, N / 2), 0.f);
  // Every value lies in [0, 1]; the 3-channel variant is P1's normals.
  for (float v : im.data) ASSERT_TRUE(v >= 0.f && v <= 1.f);
  GraspImageParams p3;
  p3.channels = 3;
  const GraspImage im3 = GraspImageMaker(s.cloud, normals, *s.map, s.g, p3).make(c);
  for (int k = 0; k < 3; ++k) EXPECT_EQ(im3.at(k, 45, 25), im.at(k, 45, 25));
  EXPECT_THROW(GraspImageMaker(s.cloud, normals, *s.map, s.g, GraspImageParams{60, 7, 0.04}),
               Error);
}

// The mirror symmetry the training script's augmentation relies on (tools/train_classifier.py,
// mirror_closing): the image of the hand mirrored across its closing direction (y -> -y) is the
// image with P1 and P2 flipped left-right and P3's depth and shadow values v -> 1 - v where set.
TEST(GraspImage, MirroringTheHandAcrossItsClosingDirectionMirrorsTheImage) {
  Scene s({kBox}, {synthetic::rig_camera(0)});
  CandidateParams p;
  p.num_candidates = 400;
  Rng rng(1);
  std::vector<Eigen::Vector3f> normals;
  generate_candidates(s.cloud, *s.map, s.views, s.g, p, rng, nullptr, &normals);
  GraspCandidate c;
  // Off-centre and tilted, so that the image is not symmetric by itself.
  const Eigen::Vector3d x = Eigen::Vector3d(0.1, 0.2, -1).normalized();
  const Eigen::Vector3d y =
      (Eigen::Vector3d(0.2, 1, 0) - Eigen::Vector3d(0.2, 1, 0).dot(x) * x).normalized();
  c.T_world_hand.linear().col(0) = x;
  c.T_world_hand.linear().col(1) = y;
  c.T_world_hand.linear().col(2) = x.cross(y);
  c.T_world_hand.translation() = Eigen::Vector3d(0.012, 0.008, 0.06 + s.g.depth - 0.03);
  GraspCandidate m = c;
  m.T_world_hand.linear().col(1) *= -1.0;  // a mirror, not a rotation: det = -1
  // The same with GPD-style dilation: filling empty pixels must keep the symmetry.
  int set_plain = 0;
  for (bool dilate : {false, true}) {
    GraspImageParams ip;
    ip.dilate = dilate;
    const GraspImageMaker maker(s.cloud, normals, *s.map, s.g, ip);
    const GraspImage a = maker.make(c), b = maker.make(m);
    const int N = a.pixels;
    int set = 0, mismatched = 0;
    for (int ch = 0; ch < 15; ++ch)
      for (int row = 0; row < N; ++row)
        for (int col = 0; col < N; ++col) {
          float expect;
          if (ch < 10) {
            expect = a.at(ch, row, N - 1 - col);
          } else if (ch == 13 || ch == 14) {
            const float v = a.at(ch, row, col);
            expect = v > 0 ? 1.f - v : 0.f;
          } else {
            expect = a.at(ch, row, col);
          }
          set += expect > 0;
          mismatched += std::abs(b.at(ch, row, col) - expect) > 1e-4f;
        }
    EXPECT_GT(set, 1000);
    // Points exactly on a pixel boundary may fall on either side: allow a handful.
    EXPECT_LT(mismatched, set / 200) << mismatched << " of " << set << " dilate " << dilate;
    if (!dilate) set_plain = set;
    // Dilation fills pixels around the sparse points (it must do something to be tested).
    if (dilate) EXPECT_GT(set, set_plain + set_plain / 10);
  }
}

// The 17-channel image's corridor (grasp_image.h): a hand-built scene where the expected pixels
// follow from the geometry. A top-down hand over the 4 x 4 x 6 cm box, fingertips 3 cm below its
// top; the corridor's rows run from the palm's start at the pre-grasp pose (palm_x - 6 cm,
// row 0) to the fingertips (row 59), over 148 mm: 2.47 mm per row.
TEST(GraspImage, TheCorridorChannelsShowAnObstacleOnTheWayInAndAnEmptyClosingRegion) {
  GripperGeometry g;
  GraspImageParams p17;
  p17.channels = 17;
  const double x0 = g.palm_x() - p17.corridor, row_m = (g.depth - x0) / 60;
  auto top_down = [&](const Eigen::Vector3d& at_box_top) {
    GraspCandidate c;
    c.T_world_hand.linear().col(0) = Eigen::Vector3d(0, 0, -1);
    c.T_world_hand.linear().col(1) = Eigen::Vector3d(0, 1, 0);
    c.T_world_hand.linear().col(2) = Eigen::Vector3d(-1, 0, 0);
    c.T_world_hand.translation() = at_box_top + Eigen::Vector3d(0, 0, g.depth - 0.03);
    return c;
  };
  const auto image = rig_image;
  auto fill_in_rows = [](const GraspImage& im, int r0, int r1) {
    double sum = 0;
    for (int row = r0; row <= r1; ++row)
      for (int col = 0; col < im.pixels; ++col) sum += im.at(15, row, col);
    return sum;
  };
  const GraspCandidate c = top_down({0, 0, 0.06});
  // The box's top lies 3 cm behind the fingertips: rows from (depth - 0.03 - x0) / row_m on.
  const int top_row = static_cast<int>((g.depth - 0.03 - x0) / row_m);
  const GraspImage clear = image({kBox}, c, p17);
  ASSERT_EQ(clear.channels, 17);
  for (float v : clear.data) ASSERT_TRUE(v >= 0.f && v <= 1.f);
  // The 15 GPD channels are the 15-channel image's.
  const GraspImage im15 = image({kBox}, c, GraspImageParams{});
  for (size_t i = 0; i < im15.data.size(); ++i) ASSERT_EQ(im15.data[i], clear.data[i]) << i;
  // Unobstructed: the box's top face fills the rows at its height; the corridor behind it
  // (rows before top_row - 1) is empty and seen (free).
  EXPECT_GT(fill_in_rows(clear, top_row - 1, top_row + 1), 5.0);
  EXPECT_EQ(fill_in_rows(clear, 0, top_row - 3), 0.0);
  // An obstacle in the corridor: a 2 cm slab 3 cm above the box top, across the hand's path (the
  // palm passes through it on the way in). Its top face fills the rows 3-5 cm behind the box top.
  const synthetic::Box slab{{-0.02, -0.05, 0.09}, {0.02, 0.05, 0.11}};
  const GraspImage blocked = image({kBox, slab}, c, p17);
  const int slab_row = static_cast<int>((g.depth - 0.03 - 0.05 - x0) / row_m);
  ASSERT_GE(slab_row, 2);
  EXPECT_GT(fill_in_rows(blocked, slab_row - 1, slab_row + 1), 5.0);
  EXPECT_EQ(fill_in_rows(clear, slab_row - 1, slab_row + 1), 0.0);
  // Below the slab's top the cameras see nothing: its inside and the space it shadows are unknown.
  double unknown_clear = 0, unknown_blocked = 0;
  for (int row = slab_row + 2; row < top_row - 2; ++row)
    for (int col = 20; col < 40; ++col) {
      unknown_clear += clear.at(16, row, col);
      unknown_blocked += blocked.at(16, row, col);
    }
  EXPECT_GT(unknown_blocked, unknown_clear + 20.0);
  // An empty closing region: the same hand 12 cm beside the box, its fingertips 3 cm above the
  // ground plane: nothing in the corridor or between the fingers, where the box filled 20+ pixels.
  const GraspImage empty = image({kBox}, top_down({0.12, 0, 0.06}), p17);
  EXPECT_EQ(fill_in_rows(empty, 0, 59), 0.0);
  EXPECT_GT(fill_in_rows(clear, top_row, 59), 20.0);
}

// Channel 16 by its definition, for hands in 40 orientations over the box and the slab that
// shadows it: per pixel, the mean over the map-resolution sample columns whose footprint covers it
// of the share of each column's samples (at their centres, T_world_hand * q) that the map calls
// unknown. Equal bit for bit: the image's loop sums the same terms in the same order, however it
// computes T_world_hand * q.
TEST(GraspImage, TheCorridorsUnknownShareIsTheMapsBySampleDefinition) {
  const synthetic::Box slab{{-0.02, -0.05, 0.09}, {0.02, 0.05, 0.11}};
  Scene s({kBox, slab}, {synthetic::rig_camera(0), synthetic::rig_camera(1)});
  CandidateParams cp;
  cp.num_candidates = 50;
  Rng rng(1);
  std::vector<Eigen::Vector3f> normals;
  generate_candidates(s.cloud, *s.map, s.views, s.g, cp, rng, nullptr, &normals);
  GraspImageParams p17;
  p17.channels = 17;
  const GraspImageMaker maker(s.cloud, normals, *s.map, s.g, p17);
  const int N = p17.pixels;
  const double x0 = s.g.palm_x() - p17.corridor, x1 = s.g.depth, width = s.g.outer_diameter(),
               height = std::max(p17.volume_height, 2.0 * s.g.wrist_radius),
               r = s.map->resolution();
  const int nx = static_cast<int>(std::ceil((x1 - x0) / r)),
            ny = static_cast<int>(std::ceil(width / r)),
            nz = static_cast<int>(std::ceil(height / r));
  auto bin = [&](double u) { return std::clamp(static_cast<int>(u * N), 0, N - 1); };
  Rng poses(9, 2);
  double unknown_total = 0;
  for (int k = 0; k < 40; ++k) {
    GraspCandidate c;
    c.T_world_hand.linear() =
        Eigen::Quaterniond(poses.normal(), poses.normal(), poses.normal(), poses.normal())
            .normalized()
            .toRotationMatrix();
    c.T_world_hand.translation() =
        Eigen::Vector3d(0.03 * poses.normal(), 0.03 * poses.normal(), 0.03 + 0.1 * poses.uniform());
    std::vector<float> unknown(static_cast<size_t>(N) * N, 0.f), count(unknown.size(), 0.f);
    for (int ix = 0; ix < nx; ++ix)
      for (int iy = 0; iy < ny; ++iy) {
        int seen = 0;
        for (int iz = 0; iz < nz; ++iz) {
          const Eigen::Vector3d q(x0 + (ix + 0.5) * (x1 - x0) / nx,
                                  -width / 2 + (iy + 0.5) * width / ny,
                                  -height / 2 + (iz + 0.5) * height / nz);
          seen += s.map->state((c.T_world_hand * q).cast<float>()) == OccupancyMap::State::Unknown;
        }
        const double e = 1e-9;
        for (int row = bin(static_cast<double>(ix) / nx); row <= bin((ix + 1.0) / nx - e); ++row)
          for (int col = bin(static_cast<double>(iy) / ny); col <= bin((iy + 1.0) / ny - e);
               ++col) {
            unknown[static_cast<size_t>(row) * N + col] += static_cast<float>(seen) / nz;
            count[static_cast<size_t>(row) * N + col] += 1.f;
          }
      }
    const GraspImage im = maker.make(c);
    for (int row = 0; row < N; ++row)
      for (int col = 0; col < N; ++col) {
        const size_t i = static_cast<size_t>(row) * N + col;
        const float want = count[i] > 0 ? unknown[i] / count[i] : 0.f;
        ASSERT_EQ(im.at(16, row, col), want) << "pose " << k << " pixel " << row << "," << col;
        unknown_total += want;
      }
  }
  EXPECT_GT(unknown_total, 100.0);  // the poses do look into unknown space
}

// The point variant (channels 4) of the same hand-built scenes: the listed points are where the
// geometry puts them in the corridor box's unit coordinates, computed here by hand.
TEST(GraspImage, ThePointListShowsTheObstacleWhereTheGeometryPutsIt) {
  GripperGeometry g;
  GraspImageParams pp;
  pp.channels = 4;
  pp.pixels = kPointListSide;
  const double x0 = g.palm_x() - pp.corridor, x1 = g.depth, width = g.outer_diameter();
  auto unit_x = [&](double x) { return (x - x0) / (x1 - x0); };
  GraspCandidate c;  // top down over the box, its top 3 cm behind the fingertips (hand x = 0.03)
  c.T_world_hand.linear().col(0) = Eigen::Vector3d(0, 0, -1);
  c.T_world_hand.linear().col(1) = Eigen::Vector3d(0, 1, 0);
  c.T_world_hand.linear().col(2) = Eigen::Vector3d(-1, 0, 0);
  c.T_world_hand.translation() = Eigen::Vector3d(0, 0, 0.06 + g.depth - 0.03);
  auto list = [&](const std::vector<synthetic::Box>& boxes, const GraspCandidate& hand) {
    return rig_image(boxes, hand, pp);
  };
  const int n = kPointListSide * kPointListSide;
  auto point = [&](const GraspImage& im, int k, int ch) {
    return im.data[static_cast<size_t>(ch) * n + k];
  };
  const GraspImage clear = list({kBox}, c);
  ASSERT_EQ(clear.channels, 4);
  ASSERT_EQ(clear.data.size(), static_cast<size_t>(4 * n));
  // Unobstructed: every point is the box's (top face at hand x = 0.03, sides down to the tips;
  // |y| <= 2 cm), within a voxel (3 mm) of it.
  const double tol_x = 0.004 / (x1 - x0), tol_y = 0.004 / width;
  for (int k = 0; k < n; ++k) {
    EXPECT_GE(point(clear, k, 0), unit_x(0.03) - tol_x) << k;
    EXPECT_LE(std::abs(point(clear, k, 1) - 0.5), 0.02 / width + tol_y) << k;
    EXPECT_GT(point(clear, k, 3), 0.f);
  }
  // The slab 3 cm above the box top (its top face at z = 0.11: hand x = -0.02) puts points there,
  // across the hand's path (y up to +-5 cm).
  const synthetic::Box slab{{-0.02, -0.05, 0.09}, {0.02, 0.05, 0.11}};
  const GraspImage blocked = list({kBox, slab}, c);
  int on_slab = 0;
  double widest = 0;
  for (int k = 0; k < n; ++k)
    if (std::abs(point(blocked, k, 0) - unit_x(-0.02)) < tol_x) {
      ++on_slab;
      widest = std::max(widest, std::abs(point(blocked, k, 1) - 0.5) * width);
    }
  EXPECT_GT(on_slab, n / 10);
  EXPECT_GT(widest, 0.04);
  // An empty box (the hand 12 cm beside the box): an all-zero list, fill 0.
  GraspCandidate beside = c;
  beside.T_world_hand.translation().x() = 0.12;
  const GraspImage empty = list({kBox}, beside);
  for (float v : empty.data) ASSERT_EQ(v, 0.f);
}
