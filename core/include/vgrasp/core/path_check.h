// Whether a path a user wrote names an existing file, without throwing: std::filesystem::exists
// throws for a name it cannot even look up (ENAMETOOLONG, found by fuzzing the pool reader), and a
// reader must answer with its own error naming its file and field instead.
#pragma once

#include <filesystem>
#include <string>
#include <system_error>

namespace vgrasp {

// "" when `path` exists; otherwise why not: "not found", or "cannot be looked up (REASON)".
inline std::string why_missing(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::exists(path, ec)) return "";
  return ec ? "cannot be looked up (" + ec.message() + ")" : "not found";
}

}  // namespace vgrasp
