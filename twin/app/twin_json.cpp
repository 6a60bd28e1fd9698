// twin.json writer and reader (internal/twin_json.h, docs/files.md). Key order is fixed by the
// order of the code below; numbers are nlohmann's shortest round-trip decimals, geometry sampled
// along a harness rounded to 0.1 um first (the scan is good to a millimetre; 0.01 mm is the
// promise), poses unrounded.
#include "twin/app/internal/twin_json.h"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <set>

#include "twin/app/internal/json_geometry.h"
#include "twin/app/internal/json_input.h"
#include "twin/core/error.h"

namespace twin::app {
namespace {
namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

constexpr double kGeometryQuantum = 1e-7;  // m

double q7(double v) {
  const double r = std::round(v / kGeometryQuantum) * kGeometryQuantum;
  return r == 0.0 ? 0.0 : r;  // no "-0"
}

Json point(const Eigen::Vector3d& p) { return Json::array({q7(p.x()), q7(p.y()), q7(p.z())}); }

Json points(const std::vector<Eigen::Vector3d>& ps) {
  Json a = Json::array();
  for (const Eigen::Vector3d& p : ps) a.push_back(point(p));
  return a;
}

Json numbers(const std::vector<double>& v, bool round) {
  Json a = Json::array();
  for (double x : v) a.push_back(round ? q7(x) : x);
  return a;
}

Json jointJson(const TwinJoint& j) {
  if (j.angular) return Json{{"rad", j.value}, {"deg", roundSignificant(j.value * 180.0 / M_PI, 12)}};
  return Json{{"m", j.value}, {"mm", roundSignificant(j.value * 1000.0, 12)}};
}

Json robotJson(const TwinRobot& r) {
  Json j;
  j["name"] = r.name;
  j["source_urdf"] = r.source_urdf.string();
  j["urdf"] = r.urdf;
  j["T_world_base"] = matrixJson(r.T_world_base);
  j["base"] = poseJson(r.T_world_base, 12);
  Json joints = Json::object();
  for (const TwinJoint& q : r.joints) joints[q.name] = jointJson(q);
  j["joints"] = joints;
  j["unobservable_joints"] = r.unobservable_joints;
  j["converged"] = r.converged;
  return j;
}

Json clampJson(const TwinClamp& c) {
  return Json{{"name", c.name},
              {"robot", c.robot},
              {"link", c.link},
              {"model", c.model},
              {"T_link_clamp", matrixJson(c.T_link_clamp)},
              {"T_world_clamp", matrixJson(c.T_world_clamp)}};
}

Json branchJson(const TwinBranch& b) {
  Json j;
  j["centerline"] = points(b.centerline);
  j["radius"] = numbers(b.radius, true);
  Json interp = Json::array();
  for (bool f : b.interpolated) interp.push_back(f);
  j["interpolated"] = interp;
  j["arc_length_m"] = numbers(b.arc_length_m, true);
  j["control_points_link"] = points(b.control_points_link);
  j["knots"] = numbers(b.knots, false);
  return j;
}

Json harnessJson(const TwinHarness& h) {
  Json j;
  j["id"] = h.id;
  j["kind"] = h.kind;
  j["branched"] = h.branched;
  j["reconstructed"] = h.reconstructed;
  if (!h.failure.empty()) j["failure"] = h.failure;
  j["points"] = h.points;
  j["robot"] = h.robot;
  j["parent_links"] = h.parent_links;
  j["clamps"] = h.clamps;
  if (!h.inferred_clamps.empty()) j["inferred_clamps"] = h.inferred_clamps;
  j["frame"] = Json{{"robot", h.frame.robot}, {"link", h.frame.link}, {"T_world_link", matrixJson(h.frame.T_world_link)}};
  j["length_m"] = q7(h.length_m);
  Json branches = Json::array();
  for (const TwinBranch& b : h.branches) branches.push_back(branchJson(b));
  j["branches"] = branches;
  Json spans = Json::array();
  for (const auto& s : h.interpolated_spans_m) spans.push_back(Json::array({q7(s[0]), q7(s[1])}));
  j["interpolated_spans_m"] = spans;
  j["confidence"] = numbers(h.confidence, false);
  j["ends"] = points(h.ends);
  j["junctions"] = points(h.junctions);
  if (!h.mesh.empty()) j["mesh"] = h.mesh;
  if (!h.mesh_obj.empty()) j["mesh_obj"] = h.mesh_obj;
  if (!h.mesh_link.empty()) j["mesh_link"] = h.mesh_link;
  j["material"] = Json{{"mass_per_m", h.material.mass_per_m}, {"bending_stiffness_Nm2", h.material.bending_stiffness_Nm2}};
  if (h.sim_to_scan) {
    const TwinSimToScan& s = *h.sim_to_scan;
    j["sim_to_scan"] = Json{{"mean_over_radius", s.mean_over_radius},
                            {"max_over_radius", s.max_over_radius},
                            {"compared_fraction", s.compared_fraction},
                            {"bending_stiffness_Nm2", s.bending_stiffness_Nm2},
                            {"rest_length_m", s.rest_length_m}};
  }
  return j;
}

// ---- reading ----

std::vector<Eigen::Vector3d> readPoints(const JsonAt& a) {
  std::vector<Eigen::Vector3d> out;
  for (std::size_t i = 0; i < a.size(); ++i) out.push_back(a[i].vector3());
  return out;
}

std::vector<double> readNumbers(const JsonAt& a) {
  std::vector<double> out;
  for (std::size_t i = 0; i < a.size(); ++i) out.push_back(a[i].number());
  return out;
}

void requireSameLength(const JsonAt& a, std::size_t n, const std::string& what) {
  if (a.size() != n) a.fail("one value per centerline point (" + std::to_string(n) + ")", std::to_string(a.size()) + " " + what);
}

TwinRobot readRobot(const JsonAt& r) {
  r.requireObject();
  TwinRobot out;
  out.name = r["name"].string();
  if (out.name.empty()) r["name"].fail("a robot name");
  out.source_urdf = r["source_urdf"].string();
  out.urdf = r["urdf"].string();
  if (out.urdf.empty()) r["urdf"].fail("the twin URDF file");
  out.T_world_base = r["T_world_base"].rigidPose();
  for (const auto& [name, v] : r["joints"].items()) {
    v.requireObject();
    TwinJoint j;
    j.name = name;
    if (auto rad = v.find("rad")) {
      j.value = rad->number();
    } else if (auto m = v.find("m")) {
      j.value = m->number();
      j.angular = false;
    } else {
      v.fail("{\"rad\": angle} or {\"m\": stroke}");
    }
    out.joints.push_back(j);
  }
  out.unobservable_joints = r["unobservable_joints"].stringArray();
  out.converged = r["converged"].boolean();
  return out;
}

TwinClamp readClamp(const JsonAt& c) {
  c.requireObject();
  TwinClamp out;
  out.name = c["name"].string();
  if (out.name.empty()) c["name"].fail("a clamp name");
  out.robot = c["robot"].string();
  out.link = c["link"].string();
  out.model = c["model"].string();
  out.T_link_clamp = c["T_link_clamp"].rigidPose();
  out.T_world_clamp = c["T_world_clamp"].rigidPose();
  return out;
}

TwinBranch readBranch(const JsonAt& b) {
  b.requireObject();
  TwinBranch out;
  out.centerline = readPoints(b["centerline"]);
  const std::size_t n = out.centerline.size();
  if (n < 2) b["centerline"].fail("at least two centerline points [x, y, z]");
  const JsonAt radius = b["radius"];
  requireSameLength(radius, n, "radii");
  for (std::size_t i = 0; i < n; ++i) out.radius.push_back(radius[i].positiveNumber());
  const JsonAt interp = b["interpolated"];
  requireSameLength(interp, n, "flags");
  for (std::size_t i = 0; i < n; ++i) out.interpolated.push_back(interp[i].boolean());
  const JsonAt arc = b["arc_length_m"];
  requireSameLength(arc, n, "arc lengths");
  for (std::size_t i = 0; i < n; ++i) {
    out.arc_length_m.push_back(arc[i].nonNegativeNumber());
    if (i > 0 && out.arc_length_m[i] < out.arc_length_m[i - 1]) arc[i].fail("a non-decreasing arc length");
  }
  out.control_points_link = readPoints(b["control_points_link"]);
  out.knots = readNumbers(b["knots"]);
  for (std::size_t i = 1; i < out.knots.size(); ++i) {
    if (out.knots[i] < out.knots[i - 1]) b["knots"][i].fail("a non-decreasing knot vector");
  }
  return out;
}

TwinHarness readHarness(const JsonAt& h, const std::set<std::string>& robots) {
  h.requireObject();
  TwinHarness out;
  out.id = h["id"].integer();
  out.kind = h["kind"].string();
  if (out.kind != "static" && out.kind != "dynamic") h["kind"].fail("\"static\" or \"dynamic\"");
  out.branched = h["branched"].boolean();
  out.reconstructed = h["reconstructed"].boolean();
  if (auto f = h.find("failure")) out.failure = f->string();
  if (!out.reconstructed && out.failure.empty()) h["reconstructed"].fail("a \"failure\" reason beside reconstructed false", "none");
  out.points = std::size_t(h["points"].integer());
  if (h["points"].integer() < 0) h["points"].fail("a point count >= 0");
  out.robot = h["robot"].string();
  if (!robots.count(out.robot)) h["robot"].fail("one of the twin's robots");
  out.parent_links = h["parent_links"].stringArray();
  out.clamps = h["clamps"].stringArray();
  if (auto inferred = h.find("inferred_clamps")) {
    out.inferred_clamps = inferred->stringArray();
    for (const std::string& c : out.inferred_clamps) {
      if (std::find(out.clamps.begin(), out.clamps.end(), c) == out.clamps.end()) inferred->fail("names among the harness's clamps");
    }
  }
  const JsonAt frame = h["frame"];
  frame.requireObject();
  out.frame.robot = frame["robot"].string();
  if (!robots.count(out.frame.robot)) frame["robot"].fail("one of the twin's robots");
  out.frame.link = frame["link"].string();
  if (out.frame.link.empty()) frame["link"].fail("a link name");
  out.frame.T_world_link = frame["T_world_link"].rigidPose();
  out.length_m = h["length_m"].nonNegativeNumber();
  const JsonAt branches = h["branches"];
  for (std::size_t i = 0; i < branches.size(); ++i) out.branches.push_back(readBranch(branches[i]));
  // Reconstructed without a centerline: a static piece described by its convex hull (the reason in
  // `failure`), which needs its mesh.
  if (out.reconstructed && out.branches.empty() && out.failure.empty()) {
    branches.fail("at least one branch for a reconstructed harness (or a \"failure\" saying why not)");
  }
  const JsonAt spans = h["interpolated_spans_m"];
  for (std::size_t i = 0; i < spans.size(); ++i) {
    if (spans[i].size() != 2) spans[i].fail("[s0, s1]");
    const double s0 = spans[i][0].nonNegativeNumber(), s1 = spans[i][1].nonNegativeNumber();
    if (s1 < s0) spans[i].fail("s0 <= s1");
    out.interpolated_spans_m.push_back({s0, s1});
  }
  const JsonAt conf = h["confidence"];
  for (std::size_t i = 0; i < conf.size(); ++i) {
    const double c = conf[i].nonNegativeNumber();
    if (c > 1.0) conf[i].fail("a share in [0, 1]");
    out.confidence.push_back(c);
  }
  out.ends = readPoints(h["ends"]);
  out.junctions = readPoints(h["junctions"]);
  for (auto [key, field] : {std::pair{"mesh", &out.mesh}, std::pair{"mesh_obj", &out.mesh_obj},
                            std::pair{"mesh_link", &out.mesh_link}}) {
    if (auto m = h.find(key)) {
      *field = m->string();
      if (field->empty()) m->fail("a mesh file relative to the twin folder");
    }
  }
  if (out.reconstructed && out.branches.empty() && out.mesh.empty()) h["reconstructed"].fail("a mesh for a harness without centerline", "none");
  const JsonAt material = h["material"];
  out.material.mass_per_m = material["mass_per_m"].positiveNumber();
  out.material.bending_stiffness_Nm2 = material["bending_stiffness_Nm2"].positiveNumber();
  if (auto s = h.find("sim_to_scan")) {
    TwinSimToScan c;
    c.mean_over_radius = (*s)["mean_over_radius"].nonNegativeNumber();
    c.max_over_radius = (*s)["max_over_radius"].nonNegativeNumber();
    if (auto f = s->find("compared_fraction")) c.compared_fraction = f->nonNegativeNumber();
    c.bending_stiffness_Nm2 = (*s)["bending_stiffness_Nm2"].positiveNumber();
    c.rest_length_m = (*s)["rest_length_m"].positiveNumber();
    out.sim_to_scan = c;
  }
  return out;
}

}  // namespace

const TwinRobot* TwinDescription::robot(const std::string& name) const {
  for (const TwinRobot& r : robots) {
    if (r.name == name) return &r;
  }
  return nullptr;
}

std::string twinJson(const TwinDescription& t) {
  Json j;
  j["format"] = kTwinFormat;
  j["version"] = kTwinVersion;
  j["cell"] = t.cell;
  j["cell_file"] = t.cell_file.string();
  j["seed"] = t.seed;
  j["safety_margin_m"] = t.safety_margin_m;
  Json robots = Json::array(), clamps = Json::array(), harnesses = Json::array(), programs = Json::array();
  for (const TwinRobot& r : t.robots) robots.push_back(robotJson(r));
  for (const TwinClamp& c : t.clamps) clamps.push_back(clampJson(c));
  for (const TwinHarness& h : t.harnesses) harnesses.push_back(harnessJson(h));
  for (const TwinProgram& p : t.programs) programs.push_back(Json{{"name", p.name}, {"robot", p.robot}, {"file", p.file.string()}});
  j["robots"] = robots;
  j["clamps"] = clamps;
  j["harnesses"] = harnesses;
  j["environment"] = Json{{"points", t.environment.points}, {"count", t.environment.count}};
  j["programs"] = programs;
  Json timing = Json::object();
  for (const auto& [stage, s] : t.timing_s) timing[stage] = roundSignificant(s, 4);
  j["timing_s"] = timing;
  return j.dump(1) + "\n";
}

TwinDescription readTwin(const fs::path& path) {
  const fs::path file = fs::is_directory(path) ? path / "twin.json" : path;
  const Json doc = readJsonFile(file);
  const JsonAt root(doc, file.string());
  root.requireObject();
  if (root["format"].string() != kTwinFormat) root["format"].fail(std::string("\"") + kTwinFormat + "\"");
  if (root["version"].integer() != kTwinVersion) root["version"].fail("version " + std::to_string(kTwinVersion));
  TwinDescription t;
  t.folder = file.parent_path();
  t.cell = root["cell"].string();
  t.cell_file = root["cell_file"].string();
  const std::int64_t seed = root["seed"].integer();
  if (seed < 0) root["seed"].fail("a seed >= 0");
  t.seed = std::uint64_t(seed);
  t.safety_margin_m = root["safety_margin_m"].nonNegativeNumber();
  std::set<std::string> robot_names, clamp_names;
  const JsonAt robots = root["robots"];
  if (robots.size() == 0) robots.fail("at least one robot");
  for (std::size_t i = 0; i < robots.size(); ++i) {
    t.robots.push_back(readRobot(robots[i]));
    if (!robot_names.insert(t.robots.back().name).second) robots[i]["name"].fail("a robot name not used before");
  }
  const JsonAt clamps = root["clamps"];
  for (std::size_t i = 0; i < clamps.size(); ++i) {
    t.clamps.push_back(readClamp(clamps[i]));
    if (!clamp_names.insert(t.clamps.back().name).second) clamps[i]["name"].fail("a clamp name not used before");
    if (!robot_names.count(t.clamps.back().robot)) clamps[i]["robot"].fail("one of the twin's robots");
  }
  const JsonAt harnesses = root["harnesses"];
  std::set<std::int64_t> ids;
  for (std::size_t i = 0; i < harnesses.size(); ++i) {
    t.harnesses.push_back(readHarness(harnesses[i], robot_names));
    if (!ids.insert(t.harnesses.back().id).second) harnesses[i]["id"].fail("a harness id not used before");
    const JsonAt hc = harnesses[i]["clamps"];
    for (std::size_t k = 0; k < t.harnesses.back().clamps.size(); ++k) {
      if (!clamp_names.count(t.harnesses.back().clamps[k])) hc[k].fail("one of the twin's clamps");
    }
  }
  const JsonAt env = root["environment"];
  t.environment.points = env["points"].string();
  if (env["count"].integer() < 0) env["count"].fail("a point count >= 0");
  t.environment.count = std::size_t(env["count"].integer());
  const JsonAt programs = root["programs"];
  for (std::size_t i = 0; i < programs.size(); ++i) {
    TwinProgram p;
    p.name = programs[i]["name"].string();
    p.robot = programs[i]["robot"].string();
    if (!robot_names.count(p.robot)) programs[i]["robot"].fail("one of the twin's robots");
    p.file = programs[i]["file"].string();
    t.programs.push_back(p);
  }
  if (auto timing = root.find("timing_s")) {
    for (const auto& [stage, s] : timing->items()) t.timing_s.emplace_back(stage, s.nonNegativeNumber());
  }
  return t;
}

}  // namespace twin::app
