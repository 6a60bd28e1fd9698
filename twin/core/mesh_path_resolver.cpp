#include "twin/core/mesh_path_resolver.h"

#include <cstdlib>
#include <optional>
#include <system_error>

#include "twin/core/error.h"
#include "twin/core/internal/text_input.h"

namespace twin {
namespace fs = std::filesystem;

namespace {

const char* kField = "<mesh filename>";

fs::path absoluteOf(const fs::path& p) {
  std::error_code ec;
  fs::path a = fs::absolute(p, ec);
  return ec ? p : a.lexically_normal();
}

// Symlinks of the existing part resolved; the rest lexically normalised.
fs::path canonicalOf(const fs::path& p) {
  std::error_code ec;
  fs::path c = fs::weakly_canonical(p, ec);
  return ec ? p.lexically_normal() : c;
}

// Component-wise prefix test on canonical absolute paths ("/a/bc" is not inside "/a/b").
bool isInside(const fs::path& path, const fs::path& root) {
  auto p = path.begin();
  for (auto r = root.begin(); r != root.end(); ++r) {
    if (r->empty()) continue;  // trailing separator
    if (p == path.end() || *p != *r) return false;
    ++p;
  }
  return true;
}

int hexValue(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

bool isSchemeChar(char c, bool first) {
  const bool alpha = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z');
  return first ? alpha : alpha || (c >= '0' && c <= '9') || c == '+' || c == '-' || c == '.';
}

[[noreturn]] void failResolve(const std::string& file, const std::string& where, const std::string& uri,
                              const std::string& expected, const std::string& why) {
  throw InputError(file, where, kField, expected, "'" + uri + "' " + why);
}

}  // namespace

MeshPathResolver::MeshPathResolver(fs::path urdf_file, std::vector<fs::path> search_roots)
    : urdf_file_(std::move(urdf_file)), urdf_dir_(absoluteOf(urdf_file_).parent_path()) {
  for (const fs::path& r : search_roots) roots_.push_back(absoluteOf(r));
}

fs::path MeshPathResolver::resolve(const std::string& uri, const std::string& where) const {
  const std::string file = urdf_file_.string();
  auto fail = [&](const std::string& expected, const std::string& why) {
    failResolve(file, where, uri, expected, why);
  };
  const std::string confined = "a mesh path inside the URDF folder or a search root";
  if (uri.empty()) fail("a mesh file name", "(empty)");

  enum class Kind { kRelative, kAbsolute, kFile, kPackage } kind = Kind::kRelative;
  std::string rest = uri;
  const std::size_t sep = uri.find("://");
  std::size_t scheme_end = 0;
  while (scheme_end < uri.size() && isSchemeChar(uri[scheme_end], scheme_end == 0)) ++scheme_end;
  if (sep != std::string::npos && sep == scheme_end && sep > 0) {
    const std::string scheme = uri.substr(0, sep);
    rest = uri.substr(sep + 3);
    if (scheme == "package") {
      kind = Kind::kPackage;
    } else if (scheme == "file") {
      kind = Kind::kFile;
      if (rest.rfind("localhost/", 0) == 0) rest = rest.substr(9);
      if (rest.empty() || rest[0] != '/') fail("file:///absolute/path (no host)", "(a file:// URI with a host)");
    } else {
      fail("a relative path, package://, file:// or an absolute path", "(unsupported scheme " + scheme + "://)");
    }
  } else if (scheme_end > 1 && scheme_end < uri.size() && uri[scheme_end] == ':') {
    // "model:x", "http:..." without "//": a URL we do not read. ("C:" style drives have one letter.)
    fail("a relative path, package://, file:// or an absolute path", "(unsupported URL form)");
  } else if (!uri.empty() && uri[0] == '/') {
    kind = Kind::kAbsolute;
  }

  // Percent-decoding; escapes that could smuggle in a path separator or a dot are refused.
  std::string decoded;
  for (std::size_t i = 0; i < rest.size(); ++i) {
    if (rest[i] != '%') {
      decoded += rest[i];
      continue;
    }
    const int hi = i + 2 < rest.size() ? hexValue(rest[i + 1]) : -1;
    const int lo = hi >= 0 ? hexValue(rest[i + 2]) : -1;
    if (lo < 0) fail("valid percent-escapes (%XX)", "(a malformed escape at byte " + std::to_string(i) + ")");
    const char c = char(hi * 16 + lo);
    if (c == '.' || c == '/' || c == '\\' || static_cast<unsigned char>(c) < 0x20 || c == 0x7f) {
      fail(confined, "(a percent-encoded '" + rest.substr(i, 3) + "' is not allowed in mesh paths)");
    }
    decoded += c;
    i += 2;
  }
  if (decoded.find('\\') != std::string::npos) fail("'/' as the path separator", "(contains a backslash)");
  if (decoded.find('\0') != std::string::npos) fail("a mesh file name", "(contains a NUL byte)");

  std::vector<std::string> parts;
  for (std::size_t pos = 0; pos <= decoded.size();) {
    const std::size_t end = std::min(decoded.find('/', pos), decoded.size());
    const std::string part = decoded.substr(pos, end - pos);
    if (part == "..") fail(confined, "('..' components are not allowed)");
    if (!part.empty() && part != ".") parts.push_back(part);
    pos = end + 1;
  }
  if (parts.empty()) fail("a mesh file name", "(no file name)");
  fs::path relative;
  for (std::size_t i = kind == Kind::kPackage ? 1 : 0; i < parts.size(); ++i) relative /= parts[i];

  // Candidate files, each with the root it must stay inside.
  std::vector<std::pair<fs::path, fs::path>> candidates;
  switch (kind) {
    case Kind::kRelative:
      candidates.emplace_back(urdf_dir_ / relative, urdf_dir_);
      break;
    case Kind::kAbsolute:
    case Kind::kFile: {
      const fs::path p = fs::path("/") / relative;
      std::vector<fs::path> allowed{urdf_dir_};
      allowed.insert(allowed.end(), roots_.begin(), roots_.end());
      for (const fs::path& root : allowed) {
        if (isInside(p, root) || isInside(canonicalOf(p), canonicalOf(root))) {
          candidates.emplace_back(p, root);
        }
      }
      if (candidates.empty()) fail(confined, "(outside " + urdf_dir_.string() + " and every search root)");
      break;
    }
    case Kind::kPackage: {
      if (parts.size() < 2) fail("package://NAME/path/to/mesh", "(no path after the package name)");
      const std::string& package = parts[0];
      for (const fs::path& root : roots_) candidates.emplace_back(root / package / relative, root);
      for (fs::path a = urdf_dir_; !a.empty(); a = a.parent_path()) {
        std::error_code ec;
        if (a.filename() == package) candidates.emplace_back(a / relative, a);
        if (fs::is_regular_file(a / package / "package.xml", ec)) {
          candidates.emplace_back(a / package / relative, a / package);
        }
        if (a == a.root_path()) break;
      }
      if (candidates.empty()) {
        fail("a package under a search root, the URDF's own package or a ROS package beside it",
             "(package '" + package + "' not found; search roots: " +
                 std::to_string(roots_.size()) + ", set RobotLoadOptions::search_roots or TWIN_PACKAGE_PATH)");
      }
      break;
    }
  }

  std::string tried;
  for (const auto& [candidate, root] : candidates) {
    std::error_code ec;
    if (!fs::exists(candidate, ec)) {
      tried += (tried.empty() ? "" : ", ") + candidate.string();
      continue;
    }
    const fs::path real = canonicalOf(candidate);
    if (!isInside(real, canonicalOf(root))) {
      // Kept short: InputError cuts each part of the message at 160 characters.
      fail("a mesh path inside " + canonicalOf(root).string(), "(resolves to " + real.string() + ")");
    }
    if (!fs::is_regular_file(real, ec)) fail("a mesh file", "(" + real.string() + " is not a regular file)");
    return real;
  }
  failResolve(file, where, uri, "an existing mesh file", "(not found: " + tried + ")");
}

std::vector<fs::path> splitPackagePath(const std::string& value) {
  std::vector<fs::path> out;
  for (std::size_t pos = 0; pos <= value.size();) {
    const std::size_t end = std::min(value.find(':', pos), value.size());
    if (end > pos) out.emplace_back(value.substr(pos, end - pos));
    pos = end + 1;
  }
  return out;
}

std::vector<fs::path> packagePathFromEnvironment() {
  const char* v = std::getenv("TWIN_PACKAGE_PATH");
  return v ? splitPackagePath(v) : std::vector<fs::path>{};
}

}  // namespace twin
