// Fuzzes the hardware configuration reader (hardware::load_hardware_config), placed where
// hardware/examples/*.yaml are, so `scene: ../../scenes/steps.yaml` resolves.
#include "fuzz_input.h"
#include "vgrasp/hardware/hardware_config.h"

using namespace vgrasp;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const fuzz::fs::path dir = fuzz::folder("hardware/examples");
  const auto file = dir / "input.yaml";
  fuzz::write_bytes(file, data, size);
  fuzz::expect_clean([&] { hardware::load_hardware_config(file.string()); });
  return 0;
}
