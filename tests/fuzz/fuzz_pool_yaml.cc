// Fuzzes the object-pool reader (world_model::load_pool): a pool YAML beside a small OBJ mesh and
// a one-body MJCF object (tests/fuzz/assets), so the mesh and MJCF entries load as well as parts.
#include "fuzz_input.h"
#include "vgrasp/world_model/object_pool.h"

using namespace vgrasp;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const fuzz::fs::path dir = [] {
    const auto d = fuzz::folder("fuzz_pool");
    for (const char* a : {"tetra.obj", "peg.xml"})
      fuzz::fs::copy_file(fuzz::fs::path(VGRASP_SOURCE_DIR) / "tests/fuzz/assets" / a, d / a);
    return d;
  }();
  const auto file = dir / "input.yaml";
  fuzz::write_bytes(file, data, size);
  fuzz::expect_clean([&] { world_model::load_pool(file.string()); });
  return 0;
}
