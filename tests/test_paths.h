// Where tests find their inputs. ../shared is required: a test that cannot find it fails, it does
// not skip.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace twin::test {

inline std::filesystem::path sourceDir() { return TWIN_SOURCE_DIR; }
inline std::filesystem::path sharedDir() { return TWIN_SHARED_DIR; }
inline std::filesystem::path sharedAssets() { return sharedDir() / "assets"; }
inline std::filesystem::path twinBinary() { return TWIN_BINARY; }

// A fresh empty folder under the build tree's testing area, unique per test.
inline std::filesystem::path scratchDir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::filesystem::path dir = std::filesystem::temp_directory_path() / "twin_tests" /
                              (std::string(info->test_suite_name()) + "." + info->name());
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

// The whole file as bytes ("" when it cannot be opened: the test's own assertions then fail).
inline std::string readFileBytes(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace twin::test
