// The summary lines `twin demo` prints after the report's path: what the twin holds and how close
// it is to the scanner's truth (from twin.json and eval.json), and the program's verdict with its
// worst event (from report.json). Missing keys give "?" or are left out, never an exception.
#pragma once

#include <nlohmann/json.hpp>

#include <string>

namespace twin::app {

// "r1 fitted to 0.023 deg max joint error and 0.1 mm base, 4 harnesses (3 dynamic), 4
// reconstructed; radius error -1.3 %, centerline 1.33 radii (mean over 3)"
std::string demoTwinLine(const nlohmann::json& twin, const nlohmann::json& eval);

// "program weld_fixture: 8.0 s, verdict fail: 1 collisions, 2 near misses, min clearance -3.0 mm
// (rope elbow_loop / environment environment)"; the worst event is the one of least clearance,
// the first of them on a tie.
std::string demoCheckLine(const nlohmann::json& report);

}  // namespace twin::app
