// libFuzzer target: Wavefront OBJ reader and the mesh checks behind it.
#include "fuzz_input.hpp"
#include "ib/mesh_checks.hpp"
#include "ib/surface_io.hpp"
#include "util/errors.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    hibmpm::NamedSurface s = hibmpm::read_obj(hibmpm::fuzz::write_input(".obj", data, size));
    hibmpm::validate_surface(s);
  } catch (const hibmpm::InputError&) {
  }
  return 0;
}
