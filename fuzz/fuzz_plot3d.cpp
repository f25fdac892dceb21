// libFuzzer target: Plot3D grid reader (format detection, ASCII and binary).
#include "fuzz_input.hpp"
#include "grid/plot3d.hpp"
#include "util/errors.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    hibmpm::read_plot3d(hibmpm::fuzz::write_input(".xyz", data, size));
  } catch (const hibmpm::InputError&) {
  }
  return 0;
}
