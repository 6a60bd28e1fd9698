#include "twin/core/internal/point_byte_source.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "twin/core/error.h"

namespace twin::pointio {

ByteSource::ByteSource(const std::filesystem::path& path, std::size_t block_bytes) : path_(path) {
  fd_ = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd_ < 0) {
    throw InputError(path.string(), "", "file", "a readable point file",
                     std::string("cannot open it: ") + std::strerror(errno));
  }
  struct stat st {};
  if (::fstat(fd_, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd_);
    fd_ = -1;
    throw InputError(path.string(), "", "file", "a regular file",
                     S_ISDIR(st.st_mode) ? "a folder" : "a device or special file");
  }
  file_size_ = static_cast<std::uint64_t>(st.st_size);
  // Sequential access: let the kernel read ahead aggressively.
  ::posix_fadvise(fd_, 0, 0, POSIX_FADV_SEQUENTIAL);
  // Small files get a small buffer (peek grows it when a request needs more).
  const std::uint64_t want = std::min<std::uint64_t>(block_bytes, file_size_ + 1);
  buffer_.resize(std::size_t(std::max<std::uint64_t>(want, 4096)));
}

ByteSource::~ByteSource() {
  if (fd_ >= 0) ::close(fd_);
}

std::string_view ByteSource::peek(std::size_t n) {
  if (end_ - begin_ >= n || eof_) return buffered();
  // Move the unconsumed tail to the front, grow if one request exceeds the buffer, then fill.
  if (begin_ > 0) {
    std::memmove(buffer_.data(), buffer_.data() + begin_, end_ - begin_);
    buffer_offset_ += begin_;
    end_ -= begin_;
    begin_ = 0;
  }
  if (n > buffer_.size()) buffer_.resize(n);
  while (end_ < n && !eof_) {
    const ssize_t got = ::read(fd_, buffer_.data() + end_, buffer_.size() - end_);
    if (got < 0) {
      if (errno == EINTR) continue;
      throw InputError(path_.string(), "byte " + std::to_string(buffer_offset_ + end_), "file",
                       "readable bytes", std::string("a read error: ") + std::strerror(errno));
    }
    if (got == 0) {
      eof_ = true;
    } else {
      end_ += static_cast<std::size_t>(got);
    }
  }
  return buffered();
}

void ByteSource::consume(std::size_t n) {
  if (n > end_ - begin_) n = end_ - begin_;
  begin_ += n;
}

LineReader::LineReader(ByteSource& source, std::size_t max_line_bytes)
    : source_(source), max_line_bytes_(max_line_bytes) {}

bool LineReader::next(std::string_view& line) {
  if (source_.offset() == 0) {
    std::string_view head = source_.peek(3);
    if (head.size() >= 3 && head.substr(0, 3) == "\xEF\xBB\xBF") source_.consume(3);
  }
  std::size_t want = 64 * 1024;
  std::size_t scanned = 0;  // bytes already searched for an ending
  for (;;) {
    std::string_view buf = source_.peek(want);
    if (buf.empty()) return false;
    const bool at_eof = buf.size() < want;  // peek gives less than asked only at the end
    const char* data = buf.data();
    const std::size_t n = buf.size();
    std::size_t i = scanned;
    for (; i < n; ++i) {
      const char c = data[i];
      if (c == '\n' || c == '\r') break;
    }
    if (i < n) {
      std::size_t ending_len = 1;
      Ending ending = data[i] == '\n' ? Ending::kLf : Ending::kCr;
      if (data[i] == '\r' && fixed_ != Ending::kCr) {
        if (i + 1 >= n && !at_eof) {  // one more byte tells \r from \r\n
          scanned = i;
          want = n + 1;
          continue;
        }
        if (i + 1 < n && data[i + 1] == '\n') {
          ending = Ending::kCrLf;
          ending_len = 2;
        }
      }
      const bool ends_here = fixed_ == Ending::kUnknown || fixed_ == ending ||
                             (fixed_ == Ending::kLf && ending == Ending::kCrLf);
      if (!ends_here) {  // not a line end under the fixed ending: scan on
        scanned = i + 1;
        continue;
      }
      if (first_ending_ == Ending::kUnknown) first_ending_ = ending;
      ++line_;
      line_offset_ = source_.offset();
      line = std::string_view(data, i);
      source_.consume(i + ending_len);
      return true;
    }
    if (at_eof) {  // last line without an ending
      ++line_;
      line_offset_ = source_.offset();
      line = std::string_view(data, n);
      source_.consume(n);
      return true;
    }
    if (n >= max_line_bytes_) {
      throw InputError(source_.path().string(), lineRef(long(line_ + 1)), "line",
                       "a line shorter than " + std::to_string(max_line_bytes_) + " bytes",
                       "no line end in the next " + std::to_string(n) + " bytes");
    }
    scanned = n;
    want = n * 2;
  }
}

}  // namespace twin::pointio
