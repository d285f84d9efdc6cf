#include "vgrasp/core/pcd_io.h"

#include <pcl/io/pcd_io.h>

#include <filesystem>

#include "vgrasp/core/atomic_file.h"
#include "vgrasp/core/error.h"
#include "vgrasp/core/pcl_conversions.h"

namespace vgrasp {

void write_pcd(const std::string& path, const Cloud& cloud) {
  const auto pcp = to_pcl(cloud);
  const auto& pc = *pcp;
  const std::string tmp = path + ".tmp";
  int rc = -1;
  try {
    // PCL refuses to write an empty binary cloud; an empty ASCII PCD is still a valid file.
    rc = cloud.size() == 0 ? pcl::io::savePCDFileASCII(tmp, pc)
                           : pcl::io::savePCDFileBinary(tmp, pc);
  } catch (const std::exception&) {
    rc = -1;
  }
  if (rc != 0) {
    std::filesystem::remove(tmp);
    throw Error(path + ": cannot write PCD");
  }
  commit_tmp(tmp, path);
}

Cloud read_pcd(const std::string& path) {
  if (!std::filesystem::exists(path)) throw Error(path + ": file not found (expected a PCD cloud)");
  pcl::PointCloud<pcl::PointXYZ> pc;
  pcl::PCDReader reader;
  int rc = -1;
  try {
    rc = reader.read(path, pc);
  } catch (const std::exception&) {
    rc = -1;
  }
  if (rc != 0) throw Error(path + ": not a readable PCD file with x y z fields");
  return from_pcl(pc);
}

}  // namespace vgrasp
