#include "twin/app/internal/check_report.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>

namespace twin::app {
namespace {

using Json = nlohmann::ordered_json;

Json number(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }
Json vec(const Eigen::Vector3d& v) { return Json::array({v.x(), v.y(), v.z()}); }
Json ref(const ObjectRef& r) { return Json{{"kind", toString(r.kind)}, {"name", r.name}}; }

std::string shortest(double v) {
  if (!std::isfinite(v)) return "";
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, res.ptr);
}

}  // namespace

std::string pairLabel(const CheckRun& run, int pair) {
  const ObjectPair& p = run.scene->pairs()[std::size_t(pair)];
  return run.scene->ref(p.a).name + "|" + run.scene->ref(p.b).name;
}

std::string pairGroup(const CheckRun& run, int pair) {
  const ObjectPair& p = run.scene->pairs()[std::size_t(pair)];
  std::string a = toString(run.scene->ref(p.a).kind), b = toString(run.scene->ref(p.b).kind);
  if (b < a && b != "environment") std::swap(a, b);
  if (a == "environment") std::swap(a, b);
  return a + "-" + b;
}

std::string checkReportJson(const CheckRun& run) {
  const CheckInputs& in = run.inputs;
  Json j;
  j["format"] = "harnesstwin-check";
  j["version"] = 1;
  j["program"] = in.motion.program;
  j["program_file"] = in.motion.source;
  j["robot"] = in.robots[std::size_t(in.motion.robot)].name;
  j["method"] = run.options.exhaustive ? "exhaustive" : "fast";
  j["duration_s"] = in.motion.duration_s;
  j["samples"] = run.timeline.times_s.size();
  j["sampling_tolerance_m"] = run.timeline.tolerance_m;
  j["sampling_step_s"] = run.timeline.step_s;
  j["max_relative_speed_mps"] = run.timeline.max_relative_speed_mps;
  j["safety_margin_m"] = run.safety_margin_m;
  j["self_margin_m"] = run.self_margin_m;
  j["min_clearance_m"] = number(run.min_clearance_m);
  j["time_of_min_s"] = run.time_of_min_s;
  j["min_pair"] = run.pair_of_min >= 0
                      ? Json{{"a", ref(run.scene->ref(run.scene->pairs()[std::size_t(run.pair_of_min)].a))},
                             {"b", ref(run.scene->ref(run.scene->pairs()[std::size_t(run.pair_of_min)].b))}}
                      : Json(nullptr);
  j["verdict"] = run.pass ? "pass" : "fail";
  Json events = Json::array();
  for (const InterferenceEvent& e : run.events) {
    events.push_back(Json{{"kind", toString(e.kind)},
                          {"start_s", e.start_s},
                          {"end_s", e.end_s},
                          {"min_clearance_m", e.min_clearance_m},
                          {"time_of_min_s", e.time_of_min_s},
                          {"a", ref(e.a)},
                          {"b", ref(e.b)},
                          {"witness_a", vec(e.witness_a)},
                          {"witness_b", vec(e.witness_b)}});
  }
  j["events"] = events;
  Json ropes = Json::array();
  for (const CheckRope& r : in.ropes.ropes) {
    ropes.push_back(Json{{"id", r.harness_id},
                         {"name", r.name},
                         {"max_strain", r.max_strain},
                         {"min_bend_radius_m", number(r.min_bend_radius_m)},
                         {"bend_radius_limit_m", r.bend_radius_limit_m},
                         {"bend_radius_ok", !(r.min_bend_radius_m < r.bend_radius_limit_m)}});
  }
  j["ropes"] = ropes;
  j["ropes_source"] = in.ropes.source;
  Json objects = Json::array();
  for (std::size_t o = 0; o < run.scene->objects().size(); ++o) objects.push_back(ref(run.scene->ref(int(o))));
  j["objects"] = objects;
  j["checked_pairs"] = run.scene->pairs().size();
  Json allowed = Json::array();
  for (const ObjectPair& p : run.scene->allowedPairs()) {
    allowed.push_back(Json::array({run.scene->ref(p.a).name, run.scene->ref(p.b).name}));
  }
  j["allowed_pairs"] = allowed;
  const DistanceFieldStats& fs = run.field->stats();
  j["environment"] = Json{{"points", fs.points},
                          {"grid_points", fs.grid_points},
                          {"voxel_m", fs.voxel_m},
                          {"grid", Json::array({fs.dims.x(), fs.dims.y(), fs.dims.z()})},
                          {"field_max_error_m", run.field->maxError()}};
  j["measurements"] = run.timeline.measurements;
  j["skipped"] = run.timeline.skipped;
  j["notes"] = in.notes;
  j["timing_s"] = Json{{"inputs", run.inputs_seconds},
                       {"rope_simulation", in.ropes.simulate_seconds},
                       {"distance_field", run.field_seconds},
                       {"distance_queries", run.timeline.measure_seconds},
                       {"posing", run.timeline.state_seconds},
                       {"sampling", run.sampling_seconds},
                       {"total", run.total_seconds},
                       {"program_seconds_per_wall_second",
                        run.sampling_seconds > 0.0 ? in.motion.duration_s / run.sampling_seconds : 0.0}};
  return j.dump(1) + "\n";
}

std::string checkClearanceCsv(const CheckRun& run) {
  std::string s = "# twin check clearance (m) per checked pair; values of samples not measured exactly are lower bounds\n";
  s += "time_s,min";
  const std::size_t pairs = run.scene->pairs().size();
  for (std::size_t p = 0; p < pairs; ++p) s += "," + pairLabel(run, int(p));
  s += "\n";
  for (std::size_t k = 0; k < run.timeline.times_s.size(); ++k) {
    double lowest = INFINITY;
    for (std::size_t p = 0; p < pairs; ++p) lowest = std::min(lowest, run.timeline.clearance[p][k]);
    s += shortest(run.timeline.times_s[k]) + "," + shortest(lowest);
    for (std::size_t p = 0; p < pairs; ++p) s += "," + shortest(run.timeline.clearance[p][k]);
    s += "\n";
  }
  return s;
}

}  // namespace twin::app
