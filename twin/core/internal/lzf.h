// LZF (Marc Lehmann's liblzf format), which PCD binary_compressed uses. The stream is a sequence
// of runs: a control byte c < 32 is followed by c + 1 literal bytes; otherwise len = c >> 5
// (7 = "read one more length byte and add it"), and with the next byte the back-reference
// offset is ((c & 31) << 8 | byte) + 1, copying len + 2 bytes from that far back in the output.
// Both directions are written from that description, not from liblzf's code.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace twin::pointio {

// Decompresses `in` into exactly `out_size` bytes at `out`. Returns an error text (the run and
// its input offset that overrun the input or output or reach before the start) or nullopt.
std::optional<std::string> lzfDecompress(const char* in, std::size_t in_size, char* out,
                                         std::size_t out_size);

// Greedy compressor with a hash of the next 3 bytes (hash chains of length 1).
std::vector<char> lzfCompress(const char* in, std::size_t in_size);

}  // namespace twin::pointio
