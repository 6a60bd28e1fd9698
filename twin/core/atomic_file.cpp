#include "twin/core/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <system_error>

#include "twin/core/error.h"

namespace twin {
namespace fs = std::filesystem;
namespace {

fs::path temporaryBeside(const fs::path& path) {
  static std::atomic<unsigned> counter{0};
  std::string name = "." + path.filename().string() + ".tmp." + std::to_string(::getpid()) + "." +
                     std::to_string(counter.fetch_add(1));
  return path.parent_path() / name;
}

void fsyncFile(const fs::path& p) {
  int fd = ::open(p.c_str(), O_RDONLY);
  if (fd >= 0) {
    ::fsync(fd);
    ::close(fd);
  }
}

}  // namespace

void writeFileAtomically(const fs::path& path, const std::function<void(std::ostream&)>& write) {
  std::error_code ec;
  const fs::path& target = path;
  if (target.empty() || target.filename().empty()) {
    throw InputError(path.string(), "", "output path", "a file name", "an empty name or a folder");
  }
  auto status = fs::status(target, ec);
  if (!ec && fs::exists(status) && !fs::is_regular_file(status)) {
    throw InputError(path.string(), "", "output path", "a regular file (or none yet)",
                     fs::is_directory(status) ? "a folder" : "a device or special file");
  }
  fs::path dir = target.parent_path().empty() ? fs::path(".") : target.parent_path();
  if (!fs::is_directory(dir, ec)) {
    throw InputError(path.string(), "", "output folder", "an existing folder",
                     "no folder " + dir.string());
  }
  const fs::path tmp = temporaryBeside(target);
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) {
      throw InputError(path.string(), "", "output", "a writable folder",
                       std::string("cannot create a file there: ") + std::strerror(errno));
    }
    try {
      write(out);
      out.flush();
    } catch (...) {
      out.close();
      fs::remove(tmp, ec);
      throw;
    }
    if (!out) {
      out.close();
      fs::remove(tmp, ec);
      throw InputError(path.string(), "", "output", "all bytes written",
                       "a write failure (disk full or I/O error)");
    }
    out.close();
    if (out.fail()) {
      fs::remove(tmp, ec);
      throw InputError(path.string(), "", "output", "all bytes written",
                       "a failure closing the file (disk full or I/O error)");
    }
  }
  fsyncFile(tmp);
  fs::rename(tmp, target, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw InputError(path.string(), "", "output", "a file that can be replaced",
                     "rename failed: " + ec.message());
  }
}

void writeFileAtomically(const fs::path& path, const std::string& contents) {
  writeFileAtomically(path, [&](std::ostream& out) {
    out.write(contents.data(), static_cast<std::streamsize>(contents.size()));
  });
}

void checkOutputIsNotInput(const fs::path& output, const std::vector<fs::path>& inputs) {
  std::error_code ec;
  for (const auto& in : inputs) {
    if (fs::exists(output, ec) && fs::exists(in, ec) && fs::equivalent(output, in, ec)) {
      throw InputError(output.string(), "", "output path", "a file other than the inputs",
                       "the input " + in.string());
    }
    if (fs::weakly_canonical(output, ec) == fs::weakly_canonical(in, ec)) {
      throw InputError(output.string(), "", "output path", "a file other than the inputs",
                       "the input " + in.string());
    }
  }
}

}  // namespace twin
