#include "vgrasp/core/grasp_image.h"

#include <cmath>

#include "vgrasp/core/error.h"
#include "vgrasp/core/point_grid.h"

namespace vgrasp {

struct GraspImageMaker::Impl {
  const Cloud& cloud;
  const std::vector<Eigen::Vector3f>& normals;
  const OccupancyMap& map;
  GripperGeometry g;
  PointGrid grid;
  Impl(const Cloud& c, const std::vector<Eigen::Vector3f>& n, const OccupancyMap& m,
       const GripperGeometry& gg)
      : cloud(c), normals(n), map(m), g(gg), grid(c.points, m.workspace(), 0.01) {}
};

GraspImageMaker::GraspImageMaker(const Cloud& cloud, const std::vector<Eigen::Vector3f>& normals,
                                 const OccupancyMap& map, const GripperGeometry& g,
                                 const GraspImageParams& p)
    : p_(p) {
  if (p.channels != 15 && p.channels != 3) throw Error("grasp image: channels must be 15 or 3");
  if (p.pixels < 8 || p.pixels > 512) throw Error("grasp image: pixels must be in 8..512");
  if (!(p.volume_height > 0 && p.volume_height < 0.5))
    throw Error("grasp image: volume_height must be in (0, 0.5) m");
  if (normals.size() != cloud.size())
    throw Error("grasp image: one normal per cloud point expected");
  impl_ = std::make_unique<Impl>(cloud, normals, map, g);
}
GraspImageMaker::~GraspImageMaker() = default;

GraspImage GraspImageMaker::make(const GraspCandidate& c) const {
  const auto& I = *impl_;
  const int N = p_.pixels;
  const double depth = I.g.depth, width = I.g.outer_diameter(), height = p_.volume_height;
  GraspImage img;
  img.channels = p_.channels;
  img.pixels = N;
  img.data.assign(static_cast<size_t>(p_.channels) * N * N, 0.f);
  // Per projection and pixel: sums of |n| (3), of the depth coordinate, the point count; and for
  // the shadow, the sum of depth coordinates of unknown samples and their count.
  const int projections = p_.channels == 15 ? 3 : 1;
  std::vector<float> acc(static_cast<size_t>(projections) * N * N * 7, 0.f);
  auto cell = [&](int proj, int row, int col) {
    return acc.data() + ((static_cast<size_t>(proj) * N + row) * N + col) * 7;
  };
  auto bin = [&](double u) { return std::min(N - 1, std::max(0, static_cast<int>(u * N))); };
  // (row, col, depth) unit coordinates of a hand-frame point for each projection.
  auto project = [&](int proj, double ux, double uy, double uz, int& row, int& col, double& d) {
    switch (proj) {
      case 0:
        row = bin(ux);
        col = bin(uy);
        d = uz;
        break;  // P1: looking along the hand axis
      case 1:
        row = bin(uz);
        col = bin(uy);
        d = ux;
        break;  // P2: looking along the approach
      default:
        row = bin(uz);
        col = bin(ux);
        d = uy;
        break;  // P3: looking along the closing direction
    }
  };
  const Eigen::Isometry3d T_hand_world = c.T_world_hand.inverse();
  const Eigen::Matrix3f R_hw = T_hand_world.linear().cast<float>();
  const Eigen::Vector3d centre_h(depth / 2, 0, 0);
  const Eigen::Vector3f centre_w = (c.T_world_hand * centre_h).cast<float>();
  const float radius =
      static_cast<float>(0.5 * std::sqrt(depth * depth + width * width + height * height));
  I.grid.radius(centre_w, radius, [&](uint32_t i) {
    const Eigen::Vector3d q = T_hand_world * I.cloud.points[i].cast<double>();
    const double ux = q.x() / depth, uy = (q.y() + width / 2) / width,
                 uz = (q.z() + height / 2) / height;
    if (ux < 0 || ux >= 1 || uy < 0 || uy >= 1 || uz < 0 || uz >= 1) return;
    const Eigen::Vector3f n = (R_hw * I.normals[i]).cwiseAbs();
    for (int proj = 0; proj < projections; ++proj) {
      int row, col;
      double d;
      project(proj, ux, uy, uz, row, col, d);
      float* a = cell(proj, row, col);
      a[0] += n.x();
      a[1] += n.y();
      a[2] += n.z();
      a[3] += static_cast<float>(d);
      a[4] += 1.f;
    }
  });
  if (p_.channels == 15) {
    // Shadow: unknown voxels (no camera saw them) sampled at the map resolution through the volume.
    const double r = I.map.resolution();
    const int nx = static_cast<int>(std::ceil(depth / r)),
              ny = static_cast<int>(std::ceil(width / r)),
              nz = static_cast<int>(std::ceil(height / r));
    // World points of the samples, stepped incrementally; the dense grid is read directly.
    const MapGridView view = I.map.grid_view();
    const Eigen::Matrix3d R = c.T_world_hand.linear();
    const Eigen::Vector3d sx = R.col(0) * (depth / nx), sy = R.col(1) * (width / ny),
                          sz = R.col(2) * (height / nz);
    const Eigen::Vector3d p0 =
        c.T_world_hand * Eigen::Vector3d(0.5 * depth / nx, 0.5 * width / ny - width / 2,
                                         0.5 * height / nz - height / 2);
    for (int ix = 0; ix < nx; ++ix)
      for (int iy = 0; iy < ny; ++iy)
        for (int iz = 0; iz < nz; ++iz) {
          const double ux = (ix + 0.5) / nx, uy = (iy + 0.5) / ny, uz = (iz + 0.5) / nz;
          const Eigen::Vector3f w = (p0 + ix * sx + iy * sy + iz * sz).cast<float>();
          const bool unknown =
              view.states ? view.at(w) == 0 : I.map.state(w) == OccupancyMap::State::Unknown;
          if (!unknown) continue;
          // A voxel covers several (smaller) pixels: splat its footprint onto each projection.
          const double hx = 0.5 / nx, hy = 0.5 / ny, hz = 0.5 / nz, e = 1e-9;
          for (int proj = 0; proj < 3; ++proj) {
            int r0, c0, r1, c1, rc, cc;
            double d, unused;
            project(proj, ux, uy, uz, rc, cc, d);  // depth of the voxel centre
            project(proj, ux - hx, uy - hy, uz - hz, r0, c0, unused);
            project(proj, ux + hx - e, uy + hy - e, uz + hz - e, r1, c1, unused);
            for (int row = r0; row <= r1; ++row)
              for (int col = c0; col <= c1; ++col) {
                float* acc_px = cell(proj, row, col);
                acc_px[5] += static_cast<float>(d);
                acc_px[6] += 1.f;
              }
          }
        }
  }
  for (int proj = 0; proj < projections; ++proj)
    for (int row = 0; row < N; ++row)
      for (int col = 0; col < N; ++col) {
        const float* a = cell(proj, row, col);
        auto out = [&](int ch) -> float& {
          return img.data[(static_cast<size_t>(proj * 5 + ch) * N + row) * N + col];
        };
        if (a[4] > 0) {
          for (int k = 0; k < 3; ++k) {
            if (p_.channels == 3)
              img.data[(static_cast<size_t>(k) * N + row) * N + col] = a[k] / a[4];
            else
              out(k) = a[k] / a[4];
          }
          if (p_.channels == 15) out(3) = 1.f - a[3] / a[4];
        }
        if (p_.channels == 15 && a[6] > 0) out(4) = a[5] / a[6];
      }
  if (p_.dilate) {
    // The point channels (|n| and depth) of each empty pixel get the mean of their occupied
    // 3 x 3 neighbours' values; the shadow channel is already splatted per voxel footprint.
    const int point_channels = p_.channels == 15 ? 4 : 3;
    const std::vector<float> before = img.data;
    for (int proj = 0; proj < projections; ++proj)
      for (int row = 0; row < N; ++row)
        for (int col = 0; col < N; ++col) {
          if (cell(proj, row, col)[4] > 0) continue;
          float sum[4] = {0, 0, 0, 0};
          int n = 0;
          for (int dr = -1; dr <= 1; ++dr)
            for (int dc = -1; dc <= 1; ++dc) {
              const int rr = row + dr, cc = col + dc;
              if (rr < 0 || rr >= N || cc < 0 || cc >= N || cell(proj, rr, cc)[4] <= 0) continue;
              ++n;
              for (int k = 0; k < point_channels; ++k)
                sum[k] += before[(static_cast<size_t>(proj * 5 + k) * N + rr) * N + cc];
            }
          if (n == 0) continue;
          for (int k = 0; k < point_channels; ++k)
            img.data[(static_cast<size_t>(proj * 5 + k) * N + row) * N + col] = sum[k] / n;
        }
  }
  return img;
}

}  // namespace vgrasp
