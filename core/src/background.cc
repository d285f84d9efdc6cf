#include "vgrasp/core/background.h"

#include <cmath>

namespace vgrasp {

int64_t BackgroundModel::key(int x, int y, int z) const {
  // 21 bits per axis: +-1M cells of 3 mm is +-3 km, far beyond any workspace.
  return (static_cast<int64_t>(x & 0x1FFFFF) << 42) | (static_cast<int64_t>(y & 0x1FFFFF) << 21) |
         static_cast<int64_t>(z & 0x1FFFFF);
}

BackgroundModel::BackgroundModel(const std::vector<Frame>& empty_field, const Workspace& ws,
                                 double cell)
    : cell_(cell) {
  const Cloud c = frames_to_cloud(empty_field, ws);
  cells_.reserve(c.size() / 4);
  for (const auto& p : c.points)
    cells_.insert(key(static_cast<int>(std::floor(p.x() / cell_)),
                      static_cast<int>(std::floor(p.y() / cell_)),
                      static_cast<int>(std::floor(p.z() / cell_))));
}

bool BackgroundModel::near(const Eigen::Vector3f& p) const {
  const int x = static_cast<int>(std::floor(p.x() / cell_)),
            y = static_cast<int>(std::floor(p.y() / cell_)),
            z = static_cast<int>(std::floor(p.z() / cell_));
  for (int dx = -1; dx <= 1; ++dx)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dz = -1; dz <= 1; ++dz)
        if (cells_.count(key(x + dx, y + dy, z + dz))) return true;
  return false;
}

}  // namespace vgrasp
