// Fuzzes the scene reader (world_model::load_scene): a scene YAML beside a copy of the rig it names
// and the repository's models one folder up, as scenes/*.yaml are laid out.
#include "fuzz_input.h"
#include "vgrasp/world_model/scene_config.h"

using namespace vgrasp;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const fuzz::fs::path dir = [] {
    const auto d = fuzz::folder("fuzz_scene");
    fuzz::fs::create_symlink(fuzz::fs::path(VGRASP_SOURCE_DIR) / "scenes/rig_fig13.yaml",
                             d / "rig_fig13.yaml");
    return d;
  }();
  const auto file = dir / "input.yaml";
  fuzz::write_bytes(file, data, size);
  fuzz::expect_clean([&] { world_model::load_scene(file.string()); });
  return 0;
}
