#include "vgrasp/core/atomic_file.h"

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>

#include "vgrasp/core/error.h"

namespace vgrasp {

void commit_tmp(const std::string& tmp_path, const std::string& path) {
  if (std::rename(tmp_path.c_str(), path.c_str()) != 0) {
    std::remove(tmp_path.c_str());
    throw Error(path + ": could not be written (rename from temporary failed)");
  }
}

std::string unique_tmp_path(const std::string& path) {
  std::string tmpl = path + ".tmp.XXXXXX";
  const int fd = mkstemp(tmpl.data());
  if (fd < 0)
    throw Error(path + ": cannot create a temporary beside it (" + std::strerror(errno) + ")");
  // mkstemp makes the file private (0600); results are for the group to read, as files
  // written the ordinary way are.
  fchmod(fd, 0644);
  close(fd);
  return tmpl;
}

void write_file_atomic(const std::string& path, std::string_view contents) {
  const std::string tmp = unique_tmp_path(path);
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    if (!f) {
      std::remove(tmp.c_str());
      throw Error(path + ": cannot open for writing");
    }
    f.write(contents.data(), static_cast<std::streamsize>(contents.size()));
    f.flush();
    if (!f) {
      f.close();
      std::remove(tmp.c_str());
      throw Error(path + ": write failed");
    }
  }
  commit_tmp(tmp, path);
}

}  // namespace vgrasp
