// Results are written whole or not at all, by any number of writers at once (core/atomic_file.h):
// each writer has its own temporary, so none fails and the file is always one writer's content.
#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

#include "vgrasp/core/atomic_file.h"
#include "vgrasp/core/error.h"

namespace fs = std::filesystem;

TEST(AtomicFile, ConcurrentWritersNeverFailAndLeaveOneWholeContent) {
  const fs::path dir = fs::temp_directory_path() / "vgrasp_test_atomic_file";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string path = (dir / "trials.jsonl").string();
  // On main before issue 15 both writers shared PATH.tmp: one's rename found the other's
  // temporary gone (measured: 1 write in 30 failed with two experiments in one folder).
  std::atomic<int> failures{0};
  auto writer = [&](char c) {
    const std::string text(64 * 1024, c);
    for (int i = 0; i < 300; ++i) try {
        vgrasp::write_file_atomic(path, text);
      } catch (const vgrasp::Error&) {
        ++failures;
      }
  };
  std::thread a(writer, 'a'), b(writer, 'b');
  a.join();
  b.join();
  EXPECT_EQ(failures.load(), 0);
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string got = ss.str();
  ASSERT_EQ(got.size(), 64u * 1024u);
  EXPECT_TRUE(got == std::string(got.size(), 'a') || got == std::string(got.size(), 'b'));
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    ++files;
    EXPECT_EQ(e.path().filename(), "trials.jsonl") << "left behind: " << e.path();
  }
  EXPECT_EQ(files, 1);
}
