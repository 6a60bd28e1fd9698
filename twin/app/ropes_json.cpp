#include "twin/app/internal/ropes_json.h"

#include <charconv>
#include <cstdio>
#include <cmath>

namespace twin::app {
namespace {

// Appends JSON pieces to one string; non-finite numbers become null.
struct Out {
  std::string s;
  void num(double v) {
    if (!std::isfinite(v)) {
      s += "null";
      return;
    }
    char buf[32];
    const auto r = std::to_chars(buf, buf + sizeof buf, v);
    s.append(buf, r.ptr);
  }
  void str(const std::string& v) {
    s += '"';
    for (char c : v) {
      if (c == '"' || c == '\\') {
        s += '\\';
        s += c;
      } else if (static_cast<unsigned char>(c) < 0x20) {
        char buf[8];
        std::snprintf(buf, sizeof buf, "\\u%04x", static_cast<unsigned char>(c));
        s += buf;
      } else {
        s += c;
      }
    }
    s += '"';
  }
  void key(const char* k) {
    s += '"';
    s += k;
    s += "\": ";
  }
  template <class T, class F>
  void list(const std::vector<T>& v, F&& each) {
    s += '[';
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (i) s += ", ";
      each(v[i]);
    }
    s += ']';
  }
};

}  // namespace

std::string ropesJson(const RopesJsonHeader& h, const sim::ProgramRopesResult& r) {
  Out o;
  o.s += "{\n ";
  o.key("format"); o.str("harnesstwin-ropes"); o.s += ",\n ";
  o.key("version"); o.num(1); o.s += ",\n ";
  o.key("program"); o.str(h.program); o.s += ",\n ";
  o.key("program_file"); o.str(h.program_file); o.s += ",\n ";
  o.key("robot"); o.str(h.robot); o.s += ",\n ";
  o.key("duration_s"); o.num(r.duration_s); o.s += ",\n ";
  o.key("report_rate_hz"); o.num(r.report_rate_hz); o.s += ",\n ";
  o.key("time_step_s"); o.num(r.time_step_s); o.s += ",\n ";
  o.key("max_link_speed_m_per_s"); o.num(r.max_link_speed_m_per_s); o.s += ",\n ";
  o.key("steps"); o.num(static_cast<double>(r.steps)); o.s += ",\n ";
  o.key("times_s"); o.list(r.times_s, [&](double t) { o.num(t); }); o.s += ",\n ";
  o.key("bend_radius_limit_m"); o.num(r.bend_radius_limit_m); o.s += ",\n ";
  o.key("ropes"); o.s += "[";
  for (std::size_t k = 0; k < r.ropes.size(); ++k) {
    const sim::RopeTrack& t = r.ropes[k];
    o.s += k ? ",\n  {" : "\n  {";
    o.key("harness_id"); o.num(t.harness_id); o.s += ", ";
    o.key("name"); o.str(t.name); o.s += ", ";
    o.key("clamps"); o.list(t.clamps, [&](const std::string& c) { o.str(c); }); o.s += ", ";
    o.key("nodes"); o.num(t.nodes); o.s += ", ";
    o.key("rest_link_length_m"); o.num(t.rest_link_length_m); o.s += ", ";
    o.key("contact_radius_m"); o.num(t.radius_m); o.s += ",\n   ";
    o.key("radius_m"); o.list(t.node_radius_m, [&](double v) { o.num(v); }); o.s += ",\n   ";
    o.key("bend_radius_limit_m"); o.num(t.bend_radius_limit_m); o.s += ", ";
    o.key("max_strain"); o.num(t.max_strain); o.s += ", ";
    o.key("max_strain_time_s"); o.num(t.max_strain_time_s); o.s += ", ";
    o.key("max_strain_link"); o.num(t.max_strain_link); o.s += ",\n   ";
    o.key("min_bend_radius_m"); o.num(t.min_bend_radius_m); o.s += ", ";
    o.key("min_bend_radius_time_s"); o.num(t.min_bend_radius_time_s); o.s += ", ";
    o.key("min_bend_radius_node"); o.num(t.min_bend_radius_node); o.s += ", ";
    o.key("bend_radius_ok"); o.s += t.bend_radius_ok ? "true" : "false"; o.s += ", ";
    o.key("max_end_error_m"); o.num(t.max_end_error_m); o.s += ",\n   ";
    o.key("min_bend_radius_at_m"); o.list(t.min_bend_radius_at, [&](double v) { o.num(v); }); o.s += ",\n   ";
    o.key("contacts"); o.s += "[";
    for (std::size_t c = 0; c < t.contacts.size(); ++c) {
      const sim::RopeContactRecord& rc = t.contacts[c];
      o.s += c ? ",\n    {" : "\n    {";
      o.key("time_s"); o.num(rc.time_s); o.s += ", ";
      o.key("node"); o.num(rc.node); o.s += ", ";
      o.key("nodes"); o.num(rc.nodes); o.s += ", ";
      o.key("clearance_m"); o.num(rc.clearance_m); o.s += ", ";
      o.key("with"); o.str(rc.with); o.s += "}";
    }
    o.s += t.contacts.empty() ? "],\n   " : "],\n   ";
    o.key("strain"); o.s += "[";
    for (std::size_t i = 0; i < t.strain.size(); ++i) {
      o.s += i ? ",\n    " : "\n    ";
      o.list(t.strain[i], [&](double v) { o.num(v); });
    }
    o.s += "],\n   ";
    o.key("positions"); o.s += "[";
    for (std::size_t i = 0; i < t.positions.size(); ++i) {
      o.s += i ? ",\n    [" : "\n    [";
      for (std::size_t n = 0; n < t.positions[i].size(); ++n) {
        for (int c = 0; c < 3; ++c) {
          if (n || c) o.s += ", ";
          o.num(t.positions[i][n][c]);
        }
      }
      o.s += "]";
    }
    o.s += "]}";
  }
  o.s += r.ropes.empty() ? "]\n}\n" : "\n ]\n}\n";
  return o.s;
}

}  // namespace twin::app
