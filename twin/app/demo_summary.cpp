#include "twin/app/internal/demo_summary.h"

#include <cstdio>
#include <sstream>

namespace twin::app {
using Json = nlohmann::json;

// "r1 at 0.01 deg max joint error, 0.2 mm base; 3 harnesses (2 dynamic), radius +1.2 %"
std::string demoTwinLine(const Json& twin, const Json& eval) {
  std::ostringstream line;
  std::size_t harnesses = 0, dynamic = 0, rebuilt = 0;
  for (const Json& h : twin.value("harnesses", Json::array())) {
    ++harnesses;
    dynamic += h.value("kind", "") == "dynamic" ? 1 : 0;
    rebuilt += h.value("reconstructed", false) ? 1 : 0;
  }
  const Json robots = eval.contains("fit") ? eval["fit"].value("robots", Json::array()) : Json::array();
  for (const Json& r : robots) {
    line << r.value("name", "?");
    if (r.contains("joint_error_deg") && r["joint_error_deg"].contains("max")) {
      char buf[128];
      std::snprintf(buf, sizeof buf, " fitted to %.3f deg max joint error and %.1f mm base, ",
                    r["joint_error_deg"]["max"].get<double>(), r.value("base_translation_error_mm", 0.0));
      line << buf;
    } else {
      line << " fitted, ";
    }
    // A wrist a whole turn off is modulo-free in the figure above, but not for its dress pack.
    const Json turns = r.value("joint_turns_off", Json::object());
    if (turns.is_object() && !turns.empty()) {
      line << "(a whole turn off:";
      for (auto it = turns.begin(); it != turns.end(); ++it) line << ' ' << it.key();
      line << "), ";
    }
  }
  line << harnesses << " harnesses (" << dynamic << " dynamic), " << rebuilt << " reconstructed";
  double radius = 0.0, centre = 0.0;
  std::size_t matched = 0;
  for (const Json& h : eval.value("harnesses", Json::array())) {
    if (!h.contains("radius_error_rel") || !h.contains("centerline_error_over_radius")) continue;
    radius += h["radius_error_rel"].value("mean", 0.0);
    centre += h["centerline_error_over_radius"].value("mean", 0.0);
    ++matched;
  }
  if (matched > 0) {
    char buf[128];
    std::snprintf(buf, sizeof buf, "; radius error %+.1f %%, centerline %.2f radii (mean over %zu)",
                  100.0 * radius / double(matched), centre / double(matched), matched);
    line << buf;
  }
  return line.str();
}

// "weld_fixture: 12.4 s, verdict fail: 1 collision, 2 near misses, min clearance -3.0 mm (rope elbow_loop / fixture_table)"
std::string demoCheckLine(const Json& report) {
  std::size_t collisions = 0, near = 0;
  // Held here: `worst` points into it after the loop (a temporary from value() would be gone).
  const Json events = report.value("events", Json::array());
  const Json* worst = nullptr;
  for (const Json& e : events) {
    if (!e.is_object()) continue;
    (e.value("kind", "") == "collision" ? collisions : near) += 1;
    if (!worst || e.value("min_clearance_m", 0.0) < worst->value("min_clearance_m", 0.0)) worst = &e;
  }
  char buf[512];
  std::snprintf(buf, sizeof buf, "program %s: %.1f s, verdict %s: %zu collisions, %zu near misses, min clearance %.1f mm",
                report.value("program", "?").c_str(), report.value("duration_s", 0.0),
                report.value("verdict", "?").c_str(), collisions, near, 1e3 * report.value("min_clearance_m", 0.0));
  std::string line = buf;
  if (worst) {
    auto side = [&](const char* key) {
      const Json s = worst->value(key, Json::object());
      if (!s.is_object()) return std::string("?");
      return s.value("kind", "?") + " " + s.value("name", "?");
    };
    line += " (" + side("a") + " / " + side("b") + ")";
  }
  return line;
}

}  // namespace twin::app
