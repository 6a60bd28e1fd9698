// Maps a URDF <mesh filename> to a file, confined to the folders the user allowed. URDF filenames
// are URLs for most ROS consumers (resource_retriever), so every form is percent-decoded first:
//   relative path       -> <URDF folder>/path
//   package://NAME/rest -> <root>/NAME/rest for each search root (in order), then, for each
//                          ancestor folder A of the URDF (nearest first), A/rest if A is named NAME
//                          (the URDF lives in its own package) and A/NAME/rest if A/NAME holds a
//                          package.xml (a ROS package beside it in a workspace); the first existing
//                          file wins and stays confined to its root or package folder. (Without the
//                          package.xml rule, the ancestor / would make package://etc/passwd valid.)
//   file:///abs, /abs   -> allowed only inside the URDF folder or a search root
// Rejected, with an InputError naming the URDF, the element and the URI: ".." components (also
// when percent-encoded, %2e%2e), percent-encoded '/', '\' or control characters, backslashes,
// other URL schemes, file:// with a host, and anything whose weakly_canonical form (symlinks
// resolved) lies outside its root. A file that does not exist is an InputError too.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace twin {

class MeshPathResolver {
 public:
  // `search_roots` are used in order (RobotLoadOptions::search_roots then TWIN_PACKAGE_PATH).
  MeshPathResolver(std::filesystem::path urdf_file, std::vector<std::filesystem::path> search_roots);

  // The existing regular file `uri` names. `where` is the URDF element for messages, e.g.
  // `line 40, <link name="l1"> <visual> <geometry> <mesh>`.
  std::filesystem::path resolve(const std::string& uri, const std::string& where) const;

  const std::vector<std::filesystem::path>& searchRoots() const { return roots_; }

 private:
  std::filesystem::path urdf_file_;
  std::filesystem::path urdf_dir_;  // absolute
  std::vector<std::filesystem::path> roots_;  // absolute
};

// Colon-separated folders of a TWIN_PACKAGE_PATH-style value; empty entries are skipped.
std::vector<std::filesystem::path> splitPackagePath(const std::string& value);

// splitPackagePath(getenv("TWIN_PACKAGE_PATH")), empty when unset.
std::vector<std::filesystem::path> packagePathFromEnvironment();

}  // namespace twin
