// The summary lines of `twin demo`, from hand-written twin.json, eval.json and report.json.
#include "twin/app/internal/demo_summary.h"

#include <gtest/gtest.h>

namespace twin::app {
namespace {
using Json = nlohmann::json;

Json event(const char* kind, double clearance, const char* a, const char* b) {
  return {{"kind", kind},
          {"min_clearance_m", clearance},
          {"a", {{"kind", "link"}, {"name", a}}},
          {"b", {{"kind", "environment"}, {"name", b}}}};
}

TEST(DemoSummary, CheckLineCountsEventsAndNamesTheWorstPair) {
  Json report = {{"program", "weld_fixture"}, {"duration_s", 8.0}, {"verdict", "fail"}, {"min_clearance_m", -0.0149}};
  // The worst event is read after the counting loop; a pointer into a copy of the events that
  // died with the loop (the bug `twin demo` had) reads freed memory, which ASan reports here.
  report["events"] = Json::array({event("near_miss", 0.02, "link_5", "fence"), event("collision", -0.0149, "link_4", "table"),
                                  event("collision", -0.0149, "link_6", "part"), event("near_miss", 0.01, "tool", "fence")});
  EXPECT_EQ(demoCheckLine(report),
            "program weld_fixture: 8.0 s, verdict fail: 2 collisions, 2 near misses, min clearance -14.9 mm "
            "(link link_4 / environment table)");
}

TEST(DemoSummary, CheckLineWithoutEventsOrKeys) {
  EXPECT_EQ(demoCheckLine(Json::object()), "program ?: 0.0 s, verdict ?: 0 collisions, 0 near misses, min clearance 0.0 mm");
  const Json report = {{"program", "p"}, {"verdict", "pass"}, {"events", Json::array({Json::object(), 3})}};
  EXPECT_EQ(demoCheckLine(report), "program p: 0.0 s, verdict pass: 0 collisions, 1 near misses, min clearance 0.0 mm (? ? / ? ?)");
}

TEST(DemoSummary, TwinLineAveragesTheMatchedHarnesses) {
  const Json twin = {{"harnesses", Json::array({{{"kind", "dynamic"}, {"reconstructed", true}},
                                                {{"kind", "static"}, {"reconstructed", true}},
                                                {{"kind", "dynamic"}, {"reconstructed", false}}})}};
  const Json eval = {
      {"fit", {{"robots", Json::array({{{"name", "r1"}, {"joint_error_deg", {{"max", 0.023}}}, {"base_translation_error_mm", 0.1}}})}}},
      {"harnesses", Json::array({{{"radius_error_rel", {{"mean", 0.01}}}, {"centerline_error_over_radius", {{"mean", 0.2}}}},
                                 {{"radius_error_rel", {{"mean", 0.03}}}, {"centerline_error_over_radius", {{"mean", 0.4}}}},
                                 {{"radius_error_rel", {{"mean", 0.5}}}}})}};
  EXPECT_EQ(demoTwinLine(twin, eval),
            "r1 fitted to 0.023 deg max joint error and 0.1 mm base, 3 harnesses (2 dynamic), 2 reconstructed; "
            "radius error +2.0 %, centerline 0.30 radii (mean over 2)");
}

TEST(DemoSummary, TwinLineNamesTheJointsAWholeTurnOff) {
  const Json eval = {{"fit", {{"robots", Json::array({{{"name", "r1"},
                                                        {"joint_error_deg", {{"max", 0.009}}},
                                                        {"base_translation_error_mm", 0.0},
                                                        {"joint_turns_off", {{"joint_a4", -1}, {"joint_a6", -1}}}}})}}}};
  EXPECT_EQ(demoTwinLine(Json::object(), eval),
            "r1 fitted to 0.009 deg max joint error and 0.0 mm base, (a whole turn off: joint_a4 joint_a6), "
            "0 harnesses (0 dynamic), 0 reconstructed");
}

}  // namespace
}  // namespace twin::app
