#include "vgrasp/core/pcd_io.h"

#include <pcl/io/pcd_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <filesystem>

#include "vgrasp/core/atomic_file.h"
#include "vgrasp/core/error.h"

namespace vgrasp {

void write_pcd(const std::string& path, const Cloud& cloud) {
  pcl::PointCloud<pcl::PointXYZ> pc;
  pc.resize(cloud.size());
  for (size_t i = 0; i < cloud.size(); ++i)
    pc[i] = pcl::PointXYZ(cloud.points[i].x(), cloud.points[i].y(), cloud.points[i].z());
  pc.width = static_cast<uint32_t>(cloud.size());
  pc.height = 1;
  pc.is_dense = true;
  const std::string tmp = path + ".tmp";
  if (cloud.size() == 0) {
    // PCL refuses to write an empty binary cloud; an empty ASCII PCD is still a valid file.
    if (pcl::io::savePCDFileASCII(tmp, pc) != 0) throw Error(path + ": cannot write PCD");
  } else if (pcl::io::savePCDFileBinary(tmp, pc) != 0) {
    throw Error(path + ": cannot write PCD");
  }
  commit_tmp(tmp, path);
}

Cloud read_pcd(const std::string& path) {
  if (!std::filesystem::exists(path)) throw Error(path + ": file not found (expected a PCD cloud)");
  pcl::PointCloud<pcl::PointXYZ> pc;
  pcl::PCDReader reader;
  if (reader.read(path, pc) != 0) throw Error(path + ": not a readable PCD file with x y z fields");
  Cloud c;
  c.points.reserve(pc.size());
  for (const auto& p : pc) {
    c.points.emplace_back(p.x, p.y, p.z);
    c.camera.push_back(0);
    c.pixel.push_back(0);
  }
  return c;
}

}  // namespace vgrasp
