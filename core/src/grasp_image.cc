#include "vgrasp/core/grasp_image.h"

#include <algorithm>
#include <cmath>

#include "vgrasp/base/error.h"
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
  if (p.channels != 15 && p.channels != 3 && p.channels != 17 && p.channels != 4)
    throw Error("grasp image: channels must be 15, 3, 17 or 4 (points)");
  if ((p.channels == 17 || p.channels == 4) &&
      !(p.corridor >= 0 && p.corridor < 0.5 && p.fill_saturation > 0))
    throw Error("grasp image: corridor must be in [0, 0.5) m and fill_saturation positive");
  if (p.pixels < 8 || p.pixels > 512) throw Error("grasp image: pixels must be in 8..512");
  if (!(p.volume_height > 0 && p.volume_height < 0.5))
    throw Error("grasp image: volume_height must be in (0, 0.5) m");
  if (normals.size() != cloud.size())
    throw Error("grasp image: one normal per cloud point expected");
  impl_ = std::make_unique<Impl>(cloud, normals, map, g);
}
GraspImageMaker::~GraspImageMaker() = default;

namespace {

// Per projection and pixel: sums of |n| (3), of the depth coordinate, the point count; and for the
// shadow, the sum of depth coordinates of unknown samples and their count.
struct Accumulator {
  int N, projections;
  std::vector<float>& acc;  // the caller's scratch, zeroed here
  Accumulator(int n, int proj, std::vector<float>& storage)
      : N(n), projections(proj), acc(storage) {
    acc.assign(static_cast<size_t>(proj) * n * n * 7, 0.f);
  }
  float* cell(int proj, int row, int col) {
    return acc.data() + ((static_cast<size_t>(proj) * N + row) * N + col) * 7;
  }
  const float* cell(int proj, int row, int col) const {
    return acc.data() + ((static_cast<size_t>(proj) * N + row) * N + col) * 7;
  }
  int bin(double u) const { return std::min(N - 1, std::max(0, static_cast<int>(u * N))); }
  // (row, col, depth) of a point in unit hand-volume coordinates, for each projection.
  void project(int proj, double ux, double uy, double uz, int& row, int& col, double& d) const {
    switch (proj) {
      case 0:  // P1: looking along the hand axis
        row = bin(ux);
        col = bin(uy);
        d = uz;
        break;
      case 1:  // P2: looking along the approach
        row = bin(uz);
        col = bin(uy);
        d = ux;
        break;
      default:  // P3: looking along the closing direction
        row = bin(uz);
        col = bin(ux);
        d = uy;
        break;
    }
  }
};

// The hand volume (depth x width x height) in the hand frame, x from the hand origin.
struct Volume {
  double depth, width, height;
};

// The cloud's points inside the volume: their |n| and depth coordinate into each projection.
void add_points(const GraspCandidate& c, const Cloud& cloud,
                const std::vector<Eigen::Vector3f>& normals, const PointGrid& grid, const Volume& v,
                Accumulator& a) {
  const Eigen::Isometry3d T_hand_world = c.T_world_hand.inverse();
  const Eigen::Matrix3f R_hw = T_hand_world.linear().cast<float>();
  const Eigen::Vector3f centre_w =
      (c.T_world_hand * Eigen::Vector3d(v.depth / 2, 0, 0)).cast<float>();
  const float radius = static_cast<float>(
      0.5 * std::sqrt(v.depth * v.depth + v.width * v.width + v.height * v.height));
  grid.radius(centre_w, radius, [&](uint32_t i) {
    const Eigen::Vector3d q = T_hand_world * cloud.points[i].cast<double>();
    const double ux = q.x() / v.depth, uy = (q.y() + v.width / 2) / v.width,
                 uz = (q.z() + v.height / 2) / v.height;
    if (ux < 0 || ux >= 1 || uy < 0 || uy >= 1 || uz < 0 || uz >= 1) return;
    const Eigen::Vector3f n = (R_hw * normals[i]).cwiseAbs();
    for (int proj = 0; proj < a.projections; ++proj) {
      int row, col;
      double d;
      a.project(proj, ux, uy, uz, row, col, d);
      float* x = a.cell(proj, row, col);
      x[0] += n.x();
      x[1] += n.y();
      x[2] += n.z();
      x[3] += static_cast<float>(d);
      x[4] += 1.f;
    }
  });
}

// Shadow: unknown voxels (no camera saw them) sampled at the map resolution through the volume,
// each splatted over its footprint on every projection (a voxel covers several smaller pixels).
void add_shadow(const GraspCandidate& c, const OccupancyMap& map, const Volume& v, Accumulator& a) {
  const double r = map.resolution();
  const int nx = static_cast<int>(std::ceil(v.depth / r)),
            ny = static_cast<int>(std::ceil(v.width / r)),
            nz = static_cast<int>(std::ceil(v.height / r));
  // World points of the samples, stepped incrementally; the dense grid is read directly.
  const MapGridView view = map.grid_view();
  const Eigen::Matrix3d R = c.T_world_hand.linear();
  const Eigen::Vector3d sx = R.col(0) * (v.depth / nx), sy = R.col(1) * (v.width / ny),
                        sz = R.col(2) * (v.height / nz);
  const Eigen::Vector3d p0 =
      c.T_world_hand * Eigen::Vector3d(0.5 * v.depth / nx, 0.5 * v.width / ny - v.width / 2,
                                       0.5 * v.height / nz - v.height / 2);
  const double hx = 0.5 / nx, hy = 0.5 / ny, hz = 0.5 / nz, e = 1e-9;
  for (int ix = 0; ix < nx; ++ix)
    for (int iy = 0; iy < ny; ++iy)
      for (int iz = 0; iz < nz; ++iz) {
        const double ux = (ix + 0.5) / nx, uy = (iy + 0.5) / ny, uz = (iz + 0.5) / nz;
        const Eigen::Vector3f w = (p0 + ix * sx + iy * sy + iz * sz).cast<float>();
        const bool unknown =
            view.states ? view.at(w) == 0 : map.state(w) == OccupancyMap::State::Unknown;
        if (!unknown) continue;
        for (int proj = 0; proj < 3; ++proj) {
          int r0, c0, r1, c1, rc, cc;
          double d, unused;
          a.project(proj, ux, uy, uz, rc, cc, d);  // depth of the voxel centre
          a.project(proj, ux - hx, uy - hy, uz - hz, r0, c0, unused);
          a.project(proj, ux + hx - e, uy + hy - e, uz + hz - e, r1, c1, unused);
          for (int row = r0; row <= r1; ++row)
            for (int col = c0; col <= c1; ++col) {
              float* x = a.cell(proj, row, col);
              x[5] += static_cast<float>(d);
              x[6] += 1.f;
            }
        }
      }
}

// The channels from the sums: mean |n| (3), 1 - mean depth, mean shadow depth, per projection.
void write_channels(const Accumulator& a, bool full, int channels, float* img) {
  const int N = a.N;
  for (int proj = 0; proj < a.projections; ++proj)
    for (int row = 0; row < N; ++row)
      for (int col = 0; col < N; ++col) {
        const float* x = a.cell(proj, row, col);
        auto out = [&](int ch) -> float& {
          return img[(static_cast<size_t>(proj * 5 + ch) * N + row) * N + col];
        };
        if (x[4] > 0) {
          for (int k = 0; k < 3; ++k) {
            if (channels == 3)
              img[(static_cast<size_t>(k) * N + row) * N + col] = x[k] / x[4];
            else
              out(k) = x[k] / x[4];
          }
          if (full) out(3) = 1.f - x[3] / x[4];
        }
        if (full && x[6] > 0) out(4) = x[5] / x[6];
      }
}

// GPD-style fill: the point channels (|n| and depth) of each empty pixel get the mean of their
// occupied 3 x 3 neighbours' values; the shadow channel is already splatted per voxel footprint.
void dilate(const Accumulator& a, bool full, int channels, float* img) {
  const int N = a.N, point_channels = full ? 4 : 3;
  const std::vector<float> before(img, img + static_cast<size_t>(channels) * N * N);
  for (int proj = 0; proj < a.projections; ++proj)
    for (int row = 0; row < N; ++row)
      for (int col = 0; col < N; ++col) {
        if (a.cell(proj, row, col)[4] > 0) continue;
        float sum[4] = {0, 0, 0, 0};
        int n = 0;
        for (int dr = -1; dr <= 1; ++dr)
          for (int dc = -1; dc <= 1; ++dc) {
            const int rr = row + dr, cc = col + dc;
            if (rr < 0 || rr >= N || cc < 0 || cc >= N || a.cell(proj, rr, cc)[4] <= 0) continue;
            ++n;
            for (int k = 0; k < point_channels; ++k)
              sum[k] += before[(static_cast<size_t>(proj * 5 + k) * N + rr) * N + cc];
          }
        if (n == 0) continue;
        for (int k = 0; k < point_channels; ++k)
          img[(static_cast<size_t>(proj * 5 + k) * N + row) * N + col] = sum[k] / n;
      }
}

}  // namespace

GraspImage GraspImageMaker::make(const GraspCandidate& c) const {
  GraspImage img;
  img.channels = p_.channels;
  img.pixels = p_.pixels;
  img.data.resize(image_size());
  ImageScratch scratch;
  make_into(c, img.data.data(), scratch);
  return img;
}

void GraspImageMaker::make_into(const GraspCandidate& c, float* out, ImageScratch& scratch) const {
  std::fill(out, out + image_size(), 0.f);
  if (p_.channels == 4) return points(c, out);
  const auto& I = *impl_;
  const int N = p_.pixels;
  const Volume v{I.g.depth, I.g.outer_diameter(), p_.volume_height};
  const bool full = p_.channels >= 15;  // the 15 GPD channels (and for 17 the corridor)
  Accumulator a(N, full ? 3 : 1, scratch.sums);
  add_points(c, I.cloud, I.normals, I.grid, v, a);
  if (full) add_shadow(c, I.map, v, a);
  write_channels(a, full, p_.channels, out);
  if (p_.dilate) dilate(a, full, p_.channels, out);
  if (p_.channels == 17) corridor(c, out, scratch.samples);
}

// Channels 15 and 16 (the header): the corridor's fill and unknown share, per P1-plane pixel.
void GraspImageMaker::corridor(const GraspCandidate& c, float* img,
                               std::vector<float>& samples) const {
  const auto& I = *impl_;
  const int N = p_.pixels;
  const double x0 = I.g.palm_x() - p_.corridor, x1 = I.g.depth, width = I.g.outer_diameter(),
               height = std::max(p_.volume_height, 2.0 * I.g.wrist_radius);
  auto pixel = [&](double x, double y, int& row, int& col) {
    const double ux = (x - x0) / (x1 - x0), uy = (y + width / 2) / width;
    if (ux < 0 || ux >= 1 || uy < 0 || uy >= 1) return false;
    row = std::min(N - 1, static_cast<int>(ux * N));
    col = std::min(N - 1, static_cast<int>(uy * N));
    return true;
  };
  float* fill = img + static_cast<size_t>(15) * N * N;
  float* unknown = fill + static_cast<size_t>(N) * N;
  const Eigen::Isometry3d T_hand_world = c.T_world_hand.inverse();
  const Eigen::Vector3f centre_w =
      (c.T_world_hand * Eigen::Vector3d(0.5 * (x0 + x1), 0, 0)).cast<float>();
  const float radius =
      static_cast<float>(0.5 * std::sqrt((x1 - x0) * (x1 - x0) + width * width + height * height));
  I.grid.radius(centre_w, radius, [&](uint32_t i) {
    const Eigen::Vector3d q = T_hand_world * I.cloud.points[i].cast<double>();
    int row, col;
    if (std::fabs(q.z()) >= height / 2 || !pixel(q.x(), q.y(), row, col)) return;
    fill[row * N + col] += 1.f;
  });
  for (int k = 0; k < N * N; ++k) fill[k] = std::min(1.f, fill[k] / p_.fill_saturation);
  // Unknown space sampled at the map's resolution through the corridor's box.
  const double r = I.map.resolution();
  const int nx = static_cast<int>(std::ceil((x1 - x0) / r)),
            ny = static_cast<int>(std::ceil(width / r)),
            nz = static_cast<int>(std::ceil(height / r));
  const MapGridView view = I.map.grid_view();
  samples.assign(static_cast<size_t>(N) * N, 0.f);
  auto bin = [&](double u) { return std::clamp(static_cast<int>(u * N), 0, N - 1); };
  // The samples' hand coordinates per axis, and T_world_hand * q as Eigen evaluates it,
  // ((R0 x + R1 y) + R2 z) + t, with the first two terms summed once per column: the same
  // doubles, bit for bit, for a fifth of the arithmetic (the corridor holds ~45,000 samples).
  std::vector<double> zs(static_cast<size_t>(nz));
  for (int iz = 0; iz < nz; ++iz)
    zs[static_cast<size_t>(iz)] = -height / 2 + (iz + 0.5) * height / nz;
  const Eigen::Matrix3d R = c.T_world_hand.linear();
  const Eigen::Vector3d t = c.T_world_hand.translation();
  for (int ix = 0; ix < nx; ++ix) {
    const Eigen::Vector3d ax = R.col(0) * (x0 + (ix + 0.5) * (x1 - x0) / nx);
    for (int iy = 0; iy < ny; ++iy) {
      const Eigen::Vector3d axy = ax + R.col(1) * (-width / 2 + (iy + 0.5) * width / ny);
      int seen_unknown = 0;
      for (int iz = 0; iz < nz; ++iz) {
        const Eigen::Vector3f w =
            ((axy + R.col(2) * zs[static_cast<size_t>(iz)]) + t).cast<float>();
        seen_unknown +=
            view.states ? view.at(w) == 0 : I.map.state(w) == OccupancyMap::State::Unknown;
      }
      // A sample's footprint covers several pixels when the map is coarser than the image.
      const double e = 1e-9;
      const int r0 = bin(static_cast<double>(ix) / nx), r1 = bin((ix + 1.0) / nx - e),
                c0 = bin(static_cast<double>(iy) / ny), c1 = bin((iy + 1.0) / ny - e);
      for (int rr = r0; rr <= r1; ++rr)
        for (int cc = c0; cc <= c1; ++cc) {
          unknown[rr * N + cc] += static_cast<float>(seen_unknown) / nz;
          samples[static_cast<size_t>(rr) * N + cc] += 1.f;
        }
    }
  }
  for (int k = 0; k < N * N; ++k)
    if (samples[static_cast<size_t>(k)] > 0) unknown[k] /= samples[static_cast<size_t>(k)];
}

// The point variant (the header): the corridor box's points as a list on the pixel grid.
void GraspImageMaker::points(const GraspCandidate& c, float* out) const {
  const auto& I = *impl_;
  const int N = p_.pixels;
  const size_t slots = static_cast<size_t>(N) * N;
  const double x0 = I.g.palm_x() - p_.corridor, x1 = I.g.depth, width = I.g.outer_diameter(),
               height = std::max(p_.volume_height, 2.0 * I.g.wrist_radius);
  const Eigen::Isometry3d T_hand_world = c.T_world_hand.inverse();
  const Eigen::Vector3d centre_h(0.5 * (x0 + x1), 0, 0);
  const Eigen::Vector3f centre_w = (c.T_world_hand * centre_h).cast<float>();
  const float radius =
      static_cast<float>(0.5 * std::sqrt((x1 - x0) * (x1 - x0) + width * width + height * height));
  std::vector<Eigen::Vector3f> found;  // unit-cube coordinates, in the grid's visiting order
  I.grid.radius(centre_w, radius, [&](uint32_t i) {
    const Eigen::Vector3d q = T_hand_world * I.cloud.points[i].cast<double>();
    const double ux = (q.x() - x0) / (x1 - x0), uy = (q.y() + width / 2) / width,
                 uz = (q.z() + height / 2) / height;
    if (ux < 0 || ux >= 1 || uy < 0 || uy >= 1 || uz < 0 || uz >= 1) return;
    found.emplace_back(static_cast<float>(ux), static_cast<float>(uy), static_cast<float>(uz));
  });
  if (found.empty()) return;  // all zero
  const float fill = std::min(1.f, static_cast<float>(found.size()) / static_cast<float>(slots));
  for (size_t k = 0; k < slots; ++k) {
    const size_t j = found.size() > slots ? k * found.size() / slots : k % found.size();
    for (int ch = 0; ch < 3; ++ch) out[ch * slots + k] = found[j][ch];
    out[3 * slots + k] = fill;
  }
}

}  // namespace vgrasp
