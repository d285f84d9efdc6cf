#include "vgrasp/core/atomic_file.h"

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <system_error>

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

namespace {

namespace fs = std::filesystem;

// Moves every entry of `from` into `to` (an existing folder), replacing files of the same name.
void move_into(const fs::path& from, const fs::path& to) {
  for (const auto& e : fs::directory_iterator(from)) {
    const fs::path dst = to / e.path().filename();
    std::error_code ec;
    if (e.is_directory() && fs::is_directory(dst)) {
      move_into(e.path(), dst);
      continue;
    }
    fs::rename(e.path(), dst, ec);
    if (ec) throw Error(dst.string() + ": could not be written (" + ec.message() + ")");
  }
}

}  // namespace

StagedFolder::StagedFolder(std::string out) : out_(std::move(out)) {
  while (out_.size() > 1 && out_.back() == '/') out_.pop_back();
  if (out_.empty()) throw Error("output folder: empty name");
  const fs::path parent = fs::path(out_).parent_path();
  std::error_code ec;
  if (!parent.empty()) fs::create_directories(parent, ec);
  if (ec) throw Error(out_ + ": cannot create its parent folder (" + ec.message() + ")");
  if (fs::exists(out_) && !fs::is_directory(out_))
    throw Error(out_ + ": exists and is not a folder (expected an output folder)");
  std::string tmpl = out_ + ".partial.XXXXXX";
  if (!mkdtemp(tmpl.data()))
    throw Error(out_ + ": cannot create a staging folder beside it (" + std::strerror(errno) + ")");
  chmod(tmpl.c_str(), 0755);  // mkdtemp makes it private; results are for the group to read
  staging_ = tmpl;
}

StagedFolder::~StagedFolder() {
  std::error_code ec;
  fs::remove_all(staging_, ec);  // after commit(): empty, or already renamed away
}

void StagedFolder::commit() {
  if (committed_) return;
  std::error_code ec;
  if (!fs::exists(out_)) {
    fs::rename(staging_, out_, ec);
    if (!ec) {
      committed_ = true;
      return;
    }
    // Another process made OUT meanwhile: merge into it file by file.
    if (!fs::is_directory(out_))
      throw Error(out_ + ": could not be written (" + ec.message() + ")");
  }
  move_into(staging_, out_);
  committed_ = true;
}

}  // namespace vgrasp
