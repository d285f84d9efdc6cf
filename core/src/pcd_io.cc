#include "vgrasp/core/pcd_io.h"

#include <pcl/io/pcd_io.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <vector>

#include "vgrasp/core/atomic_file.h"
#include "vgrasp/core/error.h"
#include "vgrasp/core/path_check.h"
#include "vgrasp/core/pcl_conversions.h"

namespace vgrasp {

void write_pcd(const std::string& path, const Cloud& cloud) {
  const auto pcp = to_pcl(cloud);
  const auto& pc = *pcp;
  const std::string tmp = unique_tmp_path(path);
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

namespace {

// PCL 1.13's PCDReader dereferences a null pointer or reads past its buffer on malformed files (an
// empty file is a segmentation fault; found by fuzzing, tests/fuzz/fuzz_pcd.cc), so the header is
// checked here first, against the PCD 0.7 format and the file's size, before PCL reads it.
constexpr size_t kMaxHeaderBytes = 64 * 1024;
constexpr uint64_t kMaxPoints = 100'000'000;

std::vector<std::string> tokens(const std::string& line) {
  std::istringstream ss(line);
  std::vector<std::string> t;
  for (std::string w; ss >> w;) t.push_back(w);
  return t;
}

uint64_t whole(const std::string& path, const std::string& key, const std::string& v, uint64_t lo,
               uint64_t hi) {
  uint64_t x = 0;
  size_t used = 0;
  try {
    if (v.empty() || v[0] == '-' || v[0] == '+') throw std::invalid_argument(v);
    x = std::stoull(v, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != v.size() || x < lo || x > hi)
    throw Error(path + ": PCD header: " + key + ": expected an integer in " + std::to_string(lo) +
                ".." + std::to_string(hi) + ", got '" + v + "'");
  return x;
}

// Returns the number of points the header declares.
uint64_t check_pcd(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw Error(path + ": cannot open (expected a PCD cloud)");
  const auto fail = [&](const std::string& what) { return Error(path + ": PCD header: " + what); };
  std::map<std::string, std::vector<std::string>> h;
  size_t header_bytes = 0;
  for (std::string line; std::getline(f, line);) {
    header_bytes += line.size() + 1;
    if (header_bytes > kMaxHeaderBytes) throw fail("no DATA line in the first 64 KiB");
    const auto t = tokens(line);
    if (t.empty() || t[0][0] == '#') continue;
    static const std::set<std::string> keys = {"VERSION", "FIELDS", "SIZE",      "TYPE",   "COUNT",
                                               "WIDTH",   "HEIGHT", "VIEWPOINT", "POINTS", "DATA"};
    if (!keys.count(t[0])) throw fail("unknown line '" + t[0] + "' (expected PCD 0.7 keys)");
    if (h.count(t[0])) throw fail(t[0] + " given twice");
    h[t[0]] = std::vector<std::string>(t.begin() + 1, t.end());
    if (t[0] == "DATA") break;
  }
  if (!h.count("DATA")) throw fail("no DATA line (not a PCD file?)");
  for (const char* k : {"FIELDS", "SIZE", "TYPE", "WIDTH"})
    if (!h.count(k)) throw fail(std::string(k) + " missing");
  const auto& fields = h["FIELDS"];
  const size_t n = fields.size();
  if (n == 0 || n > 256) throw fail("FIELDS: expected 1..256 names");
  if (h["SIZE"].size() != n || h["TYPE"].size() != n ||
      (h.count("COUNT") && h["COUNT"].size() != n))
    throw fail("FIELDS, SIZE, TYPE and COUNT must list one entry per field");
  uint64_t point_bytes = 0;
  std::set<std::string> seen;
  for (size_t i = 0; i < n; ++i) {
    if (!seen.insert(fields[i]).second) throw fail("FIELDS: '" + fields[i] + "' given twice");
    const uint64_t size = whole(path, "SIZE", h["SIZE"][i], 1, 8);
    const std::string& type = h["TYPE"][i];
    const uint64_t count = h.count("COUNT") ? whole(path, "COUNT", h["COUNT"][i], 1, 4096) : 1;
    if (!(type == "I" || type == "U" || type == "F")) throw fail("TYPE: expected I, U or F");
    if ((type == "F" && size != 4 && size != 8) ||
        (size != 1 && size != 2 && size != 4 && size != 8))
      throw fail("SIZE " + std::to_string(size) + " is not a size of type " + type);
    const bool xyz = fields[i] == "x" || fields[i] == "y" || fields[i] == "z";
    if (xyz && !(type == "F" && size == 4 && count == 1))
      throw fail("field " + fields[i] + ": expected TYPE F, SIZE 4, COUNT 1 (float coordinates)");
    point_bytes += size * count;
  }
  for (const char* c : {"x", "y", "z"})
    if (!seen.count(c)) throw fail(std::string("FIELDS: no '") + c + "' (expected x y z)");
  if (h["WIDTH"].size() != 1) throw fail("WIDTH: expected one integer");
  const uint64_t width = whole(path, "WIDTH", h["WIDTH"][0], 0, kMaxPoints);
  uint64_t height = 1;
  if (h.count("HEIGHT")) {
    if (h["HEIGHT"].size() != 1) throw fail("HEIGHT: expected one integer");
    height = whole(path, "HEIGHT", h["HEIGHT"][0], 1, kMaxPoints);
  }
  if (width * height > kMaxPoints) throw fail("WIDTH x HEIGHT above 10^8 points");
  uint64_t points = width * height;
  if (h.count("POINTS")) {
    if (h["POINTS"].size() != 1) throw fail("POINTS: expected one integer");
    if (whole(path, "POINTS", h["POINTS"][0], 0, kMaxPoints) != points)
      throw fail("POINTS must equal WIDTH x HEIGHT");
  }
  if (h.count("VIEWPOINT") && h["VIEWPOINT"].size() != 7)
    throw fail("VIEWPOINT: expected 7 numbers (tx ty tz qw qx qy qz)");
  if (h["DATA"].size() != 1) throw fail("DATA: expected ascii, binary or binary_compressed");
  const std::string data = h["DATA"][0];
  std::error_code ec;
  const uint64_t file_bytes = std::filesystem::file_size(path, ec);
  if (ec) throw Error(path + ": cannot read (" + ec.message() + ")");
  const uint64_t rest = file_bytes > header_bytes ? file_bytes - header_bytes : 0;
  const std::string short_file = "the file is shorter than its header says (" +
                                 std::to_string(points) + " points of " +
                                 std::to_string(point_bytes) + " bytes)";
  if (data == "binary") {
    if (rest < points * point_bytes) throw Error(path + ": PCD: " + short_file);
  } else if (data == "binary_compressed") {
    uint32_t sizes[2] = {0, 0};
    if (rest < sizeof sizes || !f.read(reinterpret_cast<char*>(sizes), sizeof sizes))
      throw Error(path + ": PCD: binary_compressed data without its two sizes");
    if (sizes[1] != points * point_bytes)
      throw Error(path + ": PCD: binary_compressed: the uncompressed size " +
                  std::to_string(sizes[1]) + " is not POINTS x point size (" +
                  std::to_string(points * point_bytes) + ")");
    if ((points > 0 && sizes[0] == 0) || sizes[0] > rest - sizeof sizes)
      throw Error(path + ": PCD: " + short_file);
  } else if (data == "ascii") {
    uint64_t lines = 0;
    for (std::string line; lines < points && std::getline(f, line);) {
      const auto t = tokens(line);
      if (t.empty()) continue;
      uint64_t want = 0;
      for (size_t i = 0; i < n; ++i) want += h.count("COUNT") ? std::stoull(h["COUNT"][i]) : 1;
      if (t.size() != want)
        throw Error(path + ": PCD: data line " + std::to_string(lines + 1) + " has " +
                    std::to_string(t.size()) + " values, expected " + std::to_string(want));
      ++lines;
    }
    if (lines < points) throw Error(path + ": PCD: " + short_file);
  } else {
    throw fail("DATA: expected ascii, binary or binary_compressed, got '" + data + "'");
  }
  return points;
}

}  // namespace

Cloud read_pcd(const std::string& path) {
  if (const std::string why = why_missing(path); !why.empty())
    throw Error(path + ": file " + why + " (expected a PCD cloud)");
  // An empty cloud is read here: PCL 1.13 takes &points[0] of the empty vector (undefined
  // behaviour under UBSan; found by fuzzing).
  if (check_pcd(path) == 0) return Cloud{};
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
