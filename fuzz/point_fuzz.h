// The body of the four point-file targets (ply, pcd, ptx, xyz): point_io only opens paths, so the
// bytes go to a temp file with the format's extension. A small chunk size makes every corpus file
// cross chunk boundaries; the streaming reader is driven too (openPointReader + next), then the
// whole-file reader that rebuilds grids.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz/fuzz_support.h"
#include "twin/core/error.h"
#include "twin/core/point_io.h"

namespace twin::fuzz {

inline int fuzzPointFile(const std::uint8_t* data, std::size_t size, const std::string& extension) {
  const TempInputFile file(data, size, extension);
  PointReadOptions options;
  options.chunk_points = 5;
  // Every other input rejects non-finite coordinates, so both paths are exercised.
  options.reject_non_finite = size > 0 && (data[size - 1] & 1) != 0;
  try {
    auto reader = openPointReader(file.path(), options);
    PointCloud chunk;
    while (reader->next(chunk)) {
    }
  } catch (const InputError&) {
  }
  try {
    (void)readPointCloud(file.path(), options);
  } catch (const InputError&) {
  }
  return 0;
}

}  // namespace twin::fuzz
