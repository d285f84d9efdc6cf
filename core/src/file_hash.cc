#include "vgrasp/core/file_hash.h"

#include <cstdint>
#include <cstdio>
#include <fstream>

#include "vgrasp/core/error.h"

namespace vgrasp {

std::string file_hash(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw input_error(path, "", "cannot read the file to hash it");
  uint64_t h = 1469598103934665603ull;  // FNV-1a offset basis
  char buf[1 << 16];
  while (in) {
    in.read(buf, sizeof buf);
    for (std::streamsize i = 0; i < in.gcount(); ++i) {
      h ^= static_cast<unsigned char>(buf[i]);
      h *= 1099511628211ull;  // FNV prime
    }
  }
  char out[17];
  std::snprintf(out, sizeof out, "%016llx", static_cast<unsigned long long>(h));
  return out;
}

}  // namespace vgrasp
