// Where tests find their inputs. ../shared is required: a test that cannot find it fails, it does
// not skip.
#pragma once

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <functional>
#include <fstream>
#include <sstream>
#include <string>

namespace twin::test {

inline std::filesystem::path sourceDir() { return TWIN_SOURCE_DIR; }
inline std::filesystem::path sharedDir() { return TWIN_SHARED_DIR; }
inline std::filesystem::path sharedAssets() { return sharedDir() / "assets"; }
inline std::filesystem::path twinBinary() { return TWIN_BINARY; }

// A fresh empty folder in the temporary directory, unique per test and per build tree: two build
// trees' suites running at once (a Release and a sanitizer build, two checkouts) shared the
// folder of a test they both ran, and one removed the other's inputs mid-run.
inline std::filesystem::path scratchDir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  char tree[17];
  std::snprintf(tree, sizeof tree, "%08zx", std::hash<std::string>{}(TWIN_BINARY) & 0xffffffffu);
  std::filesystem::path dir = std::filesystem::temp_directory_path() / "twin_tests" / tree /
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
