// Block-wise file input for the point readers: big read(2) calls into one reusable buffer, with the
// absolute byte offset known at all times (error messages name bytes), and a line splitter on top
// for the text formats that accepts \n, \r\n and \r-only line ends and skips a UTF-8 BOM.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace twin::pointio {

class ByteSource {
 public:
  // Opens a regular file. Throws InputError naming it if it is missing, a folder, or unreadable.
  explicit ByteSource(const std::filesystem::path& path, std::size_t block_bytes = 8u << 20);
  ~ByteSource();
  ByteSource(const ByteSource&) = delete;
  ByteSource& operator=(const ByteSource&) = delete;

  const std::filesystem::path& path() const { return path_; }
  std::uint64_t fileSize() const { return file_size_; }
  // Absolute offset of the next unconsumed byte.
  std::uint64_t offset() const { return buffer_offset_ + begin_; }
  std::uint64_t remaining() const { return file_size_ - offset(); }

  // Makes at least min(n, remaining()) bytes available contiguously and returns what is available
  // (possibly more than n; fewer only at the end of the file).
  std::string_view peek(std::size_t n);
  // What is already buffered, without reading.
  std::string_view buffered() const {
    return std::string_view(buffer_.data() + begin_, end_ - begin_);
  }
  void consume(std::size_t n);
  bool atEnd() { return peek(1).empty(); }

 private:
  std::filesystem::path path_;
  int fd_ = -1;
  std::uint64_t file_size_ = 0;
  std::vector<char> buffer_;
  std::size_t begin_ = 0, end_ = 0;
  std::uint64_t buffer_offset_ = 0;  // file offset of buffer_[0]
  bool eof_ = false;
};

class LineReader {
 public:
  enum class Ending { kUnknown, kLf, kCrLf, kCr };

  explicit LineReader(ByteSource& source, std::size_t max_line_bytes = 16u << 20);

  // The next line without its ending; false at the end of the file. A UTF-8 BOM at byte 0 is
  // skipped. The view stays valid until the next call. Throws InputError for a line longer than
  // max_line_bytes.
  bool next(std::string_view& line);
  // 1-based number of the line last returned.
  std::uint64_t lineNumber() const { return line_; }
  // Absolute byte offset where the line last returned starts.
  std::uint64_t lineOffset() const { return line_offset_; }
  // The ending of the first line. Once fixed (PLY headers before binary data), only that ending
  // ends lines, so that a binary body starting with '\n' after "end_header\r" is not eaten.
  Ending firstEnding() const { return first_ending_; }
  void fixEnding(Ending ending) { fixed_ = ending; }

 private:
  ByteSource& source_;
  std::size_t max_line_bytes_;
  std::uint64_t line_ = 0;
  std::uint64_t line_offset_ = 0;
  Ending first_ending_ = Ending::kUnknown;
  Ending fixed_ = Ending::kUnknown;
};

}  // namespace twin::pointio
