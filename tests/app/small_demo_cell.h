// The demo cell (scenarios/demo) made small for end-to-end tests of `twin build` and later stages:
// the URDF by absolute path, no program, the three stations at 0.12 deg instead of 0.07 (a third
// of the points; the fit and segmentation still see every link and dress pack).
#pragma once

#include <gtest/gtest.h>

#include <string>

#include "test_paths.h"

namespace twin::test {

inline std::string replaceOnceInCell(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

inline std::string smallDemoCellYaml() {
  std::string yaml = readFileBytes(sourceDir() / "scenarios/demo/cell.yaml");
  yaml = replaceOnceInCell(yaml, "../../assets/robots/ht_r6/ht_r6.urdf",
                           (sourceDir() / "assets/robots/ht_r6/ht_r6.urdf").string());
  yaml = replaceOnceInCell(yaml, "  - {name: weld_fixture, robot: r1, file: programs/weld_fixture.yaml}\n", "");
  yaml = replaceOnceInCell(yaml, "programs:\n", "");
  for (int i = 0; i < 3; ++i) yaml = replaceOnceInCell(yaml, "step_deg: 0.07", "step_deg: 0.12");
  return yaml;
}

}  // namespace twin::test
