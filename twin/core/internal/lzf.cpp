#include "twin/core/internal/lzf.h"

#include <algorithm>
#include <cstdint>
#include <cstring>

namespace twin::pointio {

std::optional<std::string> lzfDecompress(const char* in, std::size_t in_size, char* out,
                                         std::size_t out_size) {
  const auto* ip = reinterpret_cast<const std::uint8_t*>(in);
  const std::uint8_t* const in_end = ip + in_size;
  auto* op = reinterpret_cast<std::uint8_t*>(out);
  std::uint8_t* const out_begin = op;
  std::uint8_t* const out_end = op + out_size;
  auto at = [&](const std::uint8_t* p) {
    return "input byte " + std::to_string(p - reinterpret_cast<const std::uint8_t*>(in));
  };
  while (ip < in_end) {
    const std::uint8_t* const run = ip;
    const unsigned ctrl = *ip++;
    if (ctrl < 32) {
      const std::size_t len = ctrl + 1;
      if (std::size_t(in_end - ip) < len) return "literal run at " + at(run) + " overruns the input";
      if (std::size_t(out_end - op) < len) return "literal run at " + at(run) + " overruns the output";
      std::memcpy(op, ip, len);
      ip += len;
      op += len;
      continue;
    }
    std::size_t len = ctrl >> 5;
    if (len == 7) {
      if (ip >= in_end) return "back-reference at " + at(run) + " overruns the input";
      len += *ip++;
    }
    if (ip >= in_end) return "back-reference at " + at(run) + " overruns the input";
    const std::size_t offset = ((std::size_t(ctrl & 31) << 8) | *ip++) + 1;
    len += 2;
    if (std::size_t(op - out_begin) < offset) return "back-reference at " + at(run) + " reaches before the start";
    if (std::size_t(out_end - op) < len) return "back-reference at " + at(run) + " overruns the output";
    const std::uint8_t* ref = op - offset;
    for (std::size_t i = 0; i < len; ++i) op[i] = ref[i];  // may overlap: byte by byte
    op += len;
  }
  if (op != out_end) {
    return "the data ends after " + std::to_string(op - out_begin) + " of " +
           std::to_string(out_size) + " bytes";
  }
  return std::nullopt;
}

std::vector<char> lzfCompress(const char* in, std::size_t n) {
  constexpr std::size_t kMaxOffset = 8192, kMaxLen = 264, kHashBits = 14;
  const auto* p = reinterpret_cast<const std::uint8_t*>(in);
  std::vector<char> out;
  out.reserve(n + n / 32 + 16);
  std::vector<std::int64_t> table(std::size_t(1) << kHashBits, -1);
  std::size_t lit_start = 0;
  auto flushLiterals = [&](std::size_t end) {
    while (lit_start < end) {
      const std::size_t len = std::min<std::size_t>(32, end - lit_start);
      out.push_back(char(len - 1));
      out.insert(out.end(), in + lit_start, in + lit_start + len);
      lit_start += len;
    }
  };
  std::size_t i = 0;
  while (i + 2 < n) {
    const std::uint32_t key = std::uint32_t(p[i]) << 16 | std::uint32_t(p[i + 1]) << 8 | p[i + 2];
    const std::size_t h = (key * 2654435761u) >> (32 - kHashBits);
    const std::int64_t ref = table[h];
    table[h] = std::int64_t(i);
    if (ref >= 0 && i - std::size_t(ref) <= kMaxOffset && std::memcmp(p + ref, p + i, 3) == 0) {
      const std::size_t max_len = std::min(kMaxLen, n - i);
      std::size_t len = 3;
      while (len < max_len && p[std::size_t(ref) + len] == p[i + len]) ++len;
      flushLiterals(i);
      const std::size_t off = i - std::size_t(ref) - 1;
      const std::size_t l = len - 2;
      if (l < 7) {
        out.push_back(char((l << 5) | (off >> 8)));
      } else {
        out.push_back(char((7 << 5) | (off >> 8)));
        out.push_back(char(l - 7));
      }
      out.push_back(char(off & 255));
      i += len;
      lit_start = i;
      continue;
    }
    ++i;
  }
  flushLiterals(n);
  return out;
}

}  // namespace twin::pointio
