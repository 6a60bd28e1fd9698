// libFuzzer target for the .ply point reader (see fuzz/point_fuzz.h); replayed by ply_replay.
#include "fuzz/point_fuzz.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return twin::fuzz::fuzzPointFile(data, size, ".ply");
}
