// libFuzzer target for parseCellConfig (cell YAML text) with a fixed fake path; nothing is loaded
// from disk, paths are only resolved against the fake folder.
#include <cstddef>
#include <cstdint>

#include "fuzz/fuzz_support.h"
#include "twin/core/cell_config.h"
#include "twin/core/error.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    (void)twin::parseCellConfig(twin::fuzz::asString(data, size), "/fuzz/cells/fuzz_cell.yaml");
  } catch (const twin::InputError&) {
  }
  return 0;
}
