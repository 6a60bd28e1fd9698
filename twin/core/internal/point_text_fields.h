// Splitting text lines into fields and parsing them with std::from_chars (locale-independent, no
// allocation), for the ascii point formats. The parsers return false instead of throwing so that
// the hot loops stay small; callers build the InputError with the place.
#pragma once

#include <charconv>
#include <cstdint>
#include <iosfwd>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

namespace twin::pointio {

inline bool isBlank(char c) { return c == ' ' || c == '\t' || c == '\v' || c == '\f'; }

inline std::string_view trimBlank(std::string_view s) {
  while (!s.empty() && isBlank(s.front())) s.remove_prefix(1);
  while (!s.empty() && isBlank(s.back())) s.remove_suffix(1);
  return s;
}

// Whitespace-separated fields into `out` (cleared first). Returns the count.
inline std::size_t splitBlank(std::string_view line, std::vector<std::string_view>& out) {
  out.clear();
  const char* p = line.data();
  const char* end = p + line.size();
  while (p < end) {
    while (p < end && isBlank(*p)) ++p;
    if (p == end) break;
    const char* start = p;
    while (p < end && !isBlank(*p)) ++p;
    out.emplace_back(start, std::size_t(p - start));
  }
  return out.size();
}

// Comma-separated fields, blanks around each trimmed; "a,,b" has an empty middle field.
inline std::size_t splitComma(std::string_view line, std::vector<std::string_view>& out) {
  out.clear();
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = line.find(',', start);
    out.push_back(trimBlank(line.substr(start, comma == std::string_view::npos ? line.npos
                                                                               : comma - start)));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return out.size();
}

// from_chars does not take a leading '+', which spreadsheets and some exporters write.
inline std::string_view withoutPlus(std::string_view s) {
  if (s.size() > 1 && s[0] == '+' && s[1] != '-' && s[1] != '+') s.remove_prefix(1);
  return s;
}

enum class ParseStatus { kOk, kNotANumber, kOutOfRange };

template <typename T>
inline ParseStatus parseNumber(std::string_view s, T& value) {
  s = withoutPlus(s);
  if (s.empty()) return ParseStatus::kNotANumber;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
  if (ec == std::errc::result_out_of_range) return ParseStatus::kOutOfRange;
  if (ec != std::errc() || ptr != s.data() + s.size()) return ParseStatus::kNotANumber;
  return ParseStatus::kOk;
}

// 'text' for messages, cut after `max` characters. (Built with append: GCC 12 warns falsely about
// "'" + std::string(...), bug 105329.)
std::string quote(std::string_view text, std::size_t max = 40);

// Message text for a failed parse of `field`: "'1,5' (not a number)".
std::string describeBadNumber(std::string_view field, ParseStatus status);

// Shortest text that reads back to exactly `value`.
inline char* formatNumber(char* out, float value) {
  return std::to_chars(out, out + 32, value).ptr;
}
inline char* formatNumber(char* out, double value) {
  return std::to_chars(out, out + 32, value).ptr;
}
inline char* formatNumber(char* out, std::int64_t value) {
  return std::to_chars(out, out + 32, value).ptr;
}

// Appends formatted text to a byte buffer and hands full blocks to a stream, so that writers
// make few large writes. Call flush() at the end (the destructor does not: it may run while an
// exception unwinds).
class TextBuffer {
 public:
  explicit TextBuffer(std::ostream& out, std::size_t block = 1u << 20);
  // Room for at least `n` more bytes; returns where to write. Call commit() afterwards.
  char* reserve(std::size_t n);
  void commit(char* end) { used_ = std::size_t(end - data_.data()); }
  void append(std::string_view s);
  void flush();

 private:
  std::ostream& out_;
  std::vector<char> data_;
  std::size_t used_ = 0;
};

}  // namespace twin::pointio
