// Results are written to a temporary beside PATH (PATH.tmp.XXXXXX, unique, so concurrent writers
// never share one) and renamed onto PATH only when complete (DESIGN.md §3), so a crash never
// leaves a half-written result file.
#pragma once

#include <string>
#include <string_view>

namespace vgrasp {

void write_file_atomic(const std::string& path, std::string_view contents);
// Creates an empty, uniquely named temporary beside `path` (mkstemp) and returns its name.
std::string unique_tmp_path(const std::string& path);
// Renames a finished temporary onto its final name; throws vgrasp::Error on failure.
void commit_tmp(const std::string& tmp_path, const std::string& path);

}  // namespace vgrasp
