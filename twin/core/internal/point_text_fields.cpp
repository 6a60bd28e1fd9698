#include "twin/core/internal/point_text_fields.h"

#include <algorithm>
#include <ostream>

namespace twin::pointio {

std::string quote(std::string_view text, std::size_t max) {
  std::string out;
  out.reserve(std::min(text.size(), max) + 5);
  out += '\'';
  out.append(text.substr(0, max));
  if (text.size() > max) out += "...";
  out += '\'';
  return out;
}

std::string describeBadNumber(std::string_view field, ParseStatus status) {
  std::string text = quote(field);
  if (status == ParseStatus::kOutOfRange) return text + " (out of range)";
  if (!field.empty() && field.front() == '-') return text + " (negative)";
  if (field.find(',') != std::string_view::npos) return text + " (a decimal comma?)";
  return text + " (not a number)";
}

TextBuffer::TextBuffer(std::ostream& out, std::size_t block) : out_(out) {
  data_.resize(block + 4096);
}

char* TextBuffer::reserve(std::size_t n) {
  if (used_ + n > data_.size()) {
    flush();
    if (n > data_.size()) data_.resize(n);
  }
  return data_.data() + used_;
}

void TextBuffer::append(std::string_view s) {
  char* p = reserve(s.size());
  s.copy(p, s.size());
  commit(p + s.size());
}

void TextBuffer::flush() {
  if (used_ > 0) out_.write(data_.data(), static_cast<std::streamsize>(used_));
  used_ = 0;
}

}  // namespace twin::pointio
