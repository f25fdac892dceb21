// libFuzzer target: case files, through TOML parsing, schema validation and
// the typed configuration with its cross checks (what `hibmpm check` does).
#include "fuzz_input.hpp"
#include "io/case_config.hpp"
#include "io/case_file.hpp"
#include "util/errors.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const hibmpm::CaseFile f = hibmpm::CaseFile::load(hibmpm::fuzz::write_input(".toml", data, size));
    hibmpm::build_case_config(f);
  } catch (const hibmpm::InputError&) {
  }
  return 0;
}
