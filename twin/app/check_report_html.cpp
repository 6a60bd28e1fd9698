// report.html of `twin check`: one file, no scripts or external resources, so it opens anywhere
// (and in headless Chromium for the screenshot test).
#include <algorithm>
#include <charconv>
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "twin/app/internal/check_report.h"

namespace twin::app {
namespace {

std::string num(double v, int decimals = 3) {
  if (!std::isfinite(v)) return v > 0 ? "inf" : "-";
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed, decimals);
  return std::string(buf, r.ptr);
}

std::string esc(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '<') o += "&lt;";
    else if (c == '>') o += "&gt;";
    else if (c == '&') o += "&amp;";
    else if (c == '"') o += "&quot;";
    else o += c;
  }
  return o;
}

// One timeline: the smallest clearance of a pair group per sample, the margin, zero, event spans.
std::string timelineSvg(const CheckRun& run, const std::string& group, const std::vector<int>& pairs) {
  const auto& t = run.timeline.times_s;
  const double W = 900, H = 180, L = 60, R = 10, T = 10, B = 30;
  const double t0 = t.empty() ? 0.0 : t.front(), t1 = t.empty() ? 1.0 : std::max(t.back(), t0 + 1e-9);
  std::vector<double> y(t.size(), INFINITY);
  for (int p : pairs) {
    for (std::size_t k = 0; k < t.size(); ++k) y[k] = std::min(y[k], run.timeline.clearance[std::size_t(p)][k]);
  }
  const double margin = run.safety_margin_m;
  double ymax = 4.0 * margin, ymin = -0.02;
  for (double v : y) {
    if (std::isfinite(v)) ymin = std::min(ymin, v);
  }
  auto X = [&](double tt) { return L + (W - L - R) * (tt - t0) / (t1 - t0); };
  auto Y = [&](double v) { return T + (H - T - B) * (ymax - std::clamp(v, ymin, ymax)) / (ymax - ymin); };
  std::string s = "<svg class=\"timeline\" xmlns=\"http://www.w3.org/2000/svg\" width=\"" + num(W, 0) + "\" height=\"" +
                  num(H, 0) + "\" viewBox=\"0 0 " + num(W, 0) + " " + num(H, 0) + "\">";
  s += "<rect x=\"" + num(L, 0) + "\" y=\"" + num(T, 0) + "\" width=\"" + num(W - L - R, 0) + "\" height=\"" +
       num(H - T - B, 0) + "\" fill=\"#fafafa\" stroke=\"#999\"/>";
  for (const InterferenceEvent& e : run.events) {
    if (std::find(pairs.begin(), pairs.end(), e.pair) == pairs.end()) continue;
    s += "<rect class=\"event-span\" x=\"" + num(X(e.start_s), 1) + "\" y=\"" + num(T, 0) + "\" width=\"" +
         num(std::max(1.0, X(e.end_s) - X(e.start_s)), 1) + "\" height=\"" + num(H - T - B, 0) + "\" fill=\"" +
         (e.kind == InterferenceKind::kCollision ? "#f4b0b0" : "#f8dca0") + "\"/>";
  }
  s += "<line class=\"margin\" x1=\"" + num(L, 0) + "\" x2=\"" + num(W - R, 0) + "\" y1=\"" + num(Y(margin), 1) +
       "\" y2=\"" + num(Y(margin), 1) + "\" stroke=\"#d00\" stroke-dasharray=\"6,4\"/>";
  s += "<line x1=\"" + num(L, 0) + "\" x2=\"" + num(W - R, 0) + "\" y1=\"" + num(Y(0.0), 1) + "\" y2=\"" + num(Y(0.0), 1) +
       "\" stroke=\"#000\" stroke-width=\"0.5\"/>";
  std::string pts;
  const std::size_t stride = std::max<std::size_t>(1, t.size() / 3000);
  for (std::size_t k = 0; k < t.size(); k += stride) {
    if (!std::isfinite(y[k])) continue;
    pts += num(X(t[k]), 1) + "," + num(Y(y[k]), 1) + " ";
  }
  s += "<polyline class=\"clearance\" fill=\"none\" stroke=\"#1565c0\" stroke-width=\"1.5\" points=\"" + pts + "\"/>";
  for (double v : {ymin, 0.0, margin, ymax}) {
    s += "<text x=\"" + num(L - 4, 0) + "\" y=\"" + num(Y(v) + 4, 1) + "\" font-size=\"11\" text-anchor=\"end\">" +
         num(v, 3) + "</text>";
  }
  for (int i = 0; i <= 5; ++i) {
    const double tt = t0 + (t1 - t0) * i / 5.0;
    s += "<text x=\"" + num(X(tt), 1) + "\" y=\"" + num(H - 10, 0) + "\" font-size=\"11\" text-anchor=\"middle\">" +
         num(tt, 2) + " s</text>";
  }
  s += "<text x=\"" + num(L + 6, 0) + "\" y=\"" + num(T + 14, 0) + "\" font-size=\"12\">" + esc(group) +
       " (m; dashed: safety margin)</text></svg>";
  return s;
}

// The posed scene at the worst moment, projected orthographically from the south-east, triangles
// painted back to front with a Lambert shade; environment points as dots; witness points in red.
std::string sceneSvg(const CheckRun& run) {
  const CollisionScene& scene = *run.scene;
  const Eigen::Vector3d view = Eigen::Vector3d(1.0, -1.3, 0.9).normalized();  // towards the viewer
  const Eigen::Vector3d right = Eigen::Vector3d::UnitZ().cross(view).normalized();
  const Eigen::Vector3d up = view.cross(right);
  struct Tri {
    double depth;
    Eigen::Vector2d p[3];
    std::string colour;
  };
  std::vector<Tri> tris;
  Eigen::AlignedBox2d box;
  auto project = [&](const Eigen::Vector3d& p) { return Eigen::Vector2d(p.dot(right), p.dot(up)); };
  for (std::size_t o = 0; o < scene.objects().size(); ++o) {
    const SceneObject& obj = scene.objects()[o];
    if (obj.rope >= 0) continue;
    const Mesh mesh = scene.posedMesh(int(o));
    const bool worst = run.pair_of_min >= 0 && (scene.pairs()[std::size_t(run.pair_of_min)].a == int(o) ||
                                                scene.pairs()[std::size_t(run.pair_of_min)].b == int(o));
    const Eigen::Vector3d base = worst ? Eigen::Vector3d(230, 120, 60)
                                       : obj.kind == ObjectKind::kHarness ? Eigen::Vector3d(60, 160, 80)
                                                                          : Eigen::Vector3d(150, 160, 185);
    const std::size_t stride = std::max<std::size_t>(1, mesh.triangles.size() / 6000);
    for (std::size_t i = 0; i < mesh.triangles.size(); i += stride) {
      const auto& t = mesh.triangles[i];
      const Eigen::Vector3d a = mesh.vertices[std::size_t(t[0])], b = mesh.vertices[std::size_t(t[1])],
                            c = mesh.vertices[std::size_t(t[2])];
      const Eigen::Vector3d n = (b - a).cross(c - a);
      if (n.norm() <= 0.0 || n.dot(view) <= 0.0) continue;  // back faces
      const double shade = 0.35 + 0.65 * n.normalized().dot(view);
      Tri tri;
      tri.depth = ((a + b + c) / 3.0).dot(view);
      tri.p[0] = project(a);
      tri.p[1] = project(b);
      tri.p[2] = project(c);
      for (const auto& p : tri.p) box.extend(p);
      const Eigen::Vector3i rgb = (base * shade).cast<int>().cwiseMin(255);
      tri.colour = "rgb(" + std::to_string(rgb.x()) + "," + std::to_string(rgb.y()) + "," + std::to_string(rgb.z()) + ")";
      tris.push_back(std::move(tri));
    }
  }
  for (std::size_t r = 0; r < scene.description().ropes.size(); ++r) {
    for (const auto& p : scene.ropeNodes(int(r))) box.extend(project(p));
  }
  if (box.isEmpty()) box.extend(Eigen::Vector2d(0, 0));
  const Eigen::Vector2d pad(0.3, 0.3);
  box = Eigen::AlignedBox2d(box.min() - pad, box.max() + pad);
  const double W = 900, H = 600;
  const double scale = std::min(W / box.sizes().x(), H / box.sizes().y());
  auto S = [&](const Eigen::Vector2d& p) {
    return num((p.x() - box.min().x()) * scale, 1) + "," + num(H - (p.y() - box.min().y()) * scale, 1);
  };
  std::string s = "<svg class=\"scene\" xmlns=\"http://www.w3.org/2000/svg\" width=\"900\" height=\"600\" viewBox=\"0 0 900 600\">"
                  "<rect width=\"900\" height=\"600\" fill=\"#ffffff\" stroke=\"#999\"/>";
  // Environment points near the robot (up to 6000, evenly strided).
  const auto& env = run.field->points();
  std::vector<std::size_t> near;
  const Eigen::AlignedBox2d inner(box.min(), box.max());
  for (std::size_t i = 0; i < env.size(); ++i) {
    if (inner.contains(project(env[i].cast<double>()))) near.push_back(i);
  }
  const std::size_t es = std::max<std::size_t>(1, near.size() / 6000);
  for (std::size_t i = 0; i < near.size(); i += es) {
    const Eigen::Vector2d q = project(env[near[i]].cast<double>());
    s += "<circle cx=\"" + num((q.x() - box.min().x()) * scale, 1) + "\" cy=\"" + num(H - (q.y() - box.min().y()) * scale, 1) +
         "\" r=\"0.8\" fill=\"#888\"/>";
  }
  std::sort(tris.begin(), tris.end(), [](const Tri& a, const Tri& b) { return a.depth < b.depth; });
  for (const Tri& t : tris) {
    s += "<polygon points=\"" + S(t.p[0]) + " " + S(t.p[1]) + " " + S(t.p[2]) + "\" fill=\"" + t.colour + "\"/>";
  }
  for (std::size_t r = 0; r < scene.description().ropes.size(); ++r) {
    std::string pts;
    for (const auto& p : scene.ropeNodes(int(r))) pts += S(project(p)) + " ";
    const double width = 2.0 * scene.description().ropes[r].radius_m.front() * scale;
    s += "<polyline class=\"rope\" fill=\"none\" stroke=\"#2e7d32\" stroke-linecap=\"round\" stroke-width=\"" +
         num(std::max(1.5, width), 1) + "\" points=\"" + pts + "\"/>";
  }
  if (run.pair_of_min >= 0) {
    const std::string a = S(project(run.at_min.witness_a)), b = S(project(run.at_min.witness_b));
    const auto split = [](const std::string& xy) { return std::make_pair(xy.substr(0, xy.find(',')), xy.substr(xy.find(',') + 1)); };
    const auto [ax, ay] = split(a);
    const auto [bx, by] = split(b);
    s += "<line class=\"witness\" x1=\"" + ax + "\" y1=\"" + ay + "\" x2=\"" + bx + "\" y2=\"" + by +
         "\" stroke=\"#d00\" stroke-width=\"2\"/><circle cx=\"" + ax + "\" cy=\"" + ay + "\" r=\"5\" fill=\"none\" stroke=\"#d00\" stroke-width=\"2\"/>"
         "<circle cx=\"" + bx + "\" cy=\"" + by + "\" r=\"5\" fill=\"none\" stroke=\"#d00\" stroke-width=\"2\"/>";
  }
  s += "<text x=\"10\" y=\"20\" font-size=\"13\">t = " + num(run.time_of_min_s, 3) + " s, clearance " +
       num(run.min_clearance_m * 1000.0, 1) + " mm (red: witness points; orange: the pair)</text></svg>";
  return s;
}

}  // namespace

std::string checkReportHtml(const CheckRun& run) {
  const CheckInputs& in = run.inputs;
  std::string h = "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>twin check: " +
                  esc(in.motion.program) + "</title><style>"
                  "body{font-family:sans-serif;margin:24px;color:#222}table{border-collapse:collapse}"
                  "td,th{border:1px solid #bbb;padding:3px 8px;text-align:left}th{background:#eee}"
                  ".pass{color:#fff;background:#2e7d32;padding:4px 12px}.fail{color:#fff;background:#c62828;padding:4px 12px}"
                  "</style></head><body>\n";
  h += "<h1>Interference check: " + esc(in.motion.program) + " <span id=\"verdict\" class=\"" +
       std::string(run.pass ? "pass" : "fail") + "\">" + (run.pass ? "PASS" : "FAIL") + "</span></h1>\n";
  h += "<table id=\"summary\"><tr><th>twin</th><td>" + esc(in.folder.string()) + " (cell " + esc(in.twin.cell) +
       ")</td></tr><tr><th>program</th><td>" + esc(in.motion.source) + "</td></tr><tr><th>duration</th><td>" +
       num(in.motion.duration_s, 3) + " s</td></tr><tr><th>method</th><td>" +
       (run.options.exhaustive ? "exhaustive reference" : "fast (distance field + exact near the margin)") +
       "</td></tr><tr><th>samples</th><td>" + std::to_string(run.timeline.times_s.size()) +
       (run.timeline.adaptive ? " (adaptive, finest step " : " (step ") + num(run.timeline.step_s * 1000.0, 2) +
       " ms; no pair moves closer by more than " +
       num(run.timeline.tolerance_m * 1000.0, 1) + " mm between samples)</td></tr><tr><th>safety margin</th><td>" +
       num(run.safety_margin_m * 1000.0, 1) + " mm (" +
       num(run.self_margin_m * 1000.0, 1) +
       " mm between two links of one robot)</td></tr><tr><th>minimum clearance</th><td>" +
       num(run.min_clearance_m * 1000.0, 1) + " mm at " + num(run.time_of_min_s, 3) + " s" +
       (run.pair_of_min >= 0 ? " (" + esc(pairLabel(run, run.pair_of_min)) + ")" : "") +
       "</td></tr><tr><th>events</th><td>" + std::to_string(run.events.size()) + "</td></tr><tr><th>checked pairs</th><td>" +
       std::to_string(run.scene->pairs().size()) + " (" + std::to_string(run.scene->allowedPairs().size()) +
       " allowed pairs left out)</td></tr><tr><th>environment</th><td>" + std::to_string(run.field->stats().points) +
       " points</td></tr></table>\n";
  for (const std::string& note : in.notes) h += "<p class=\"note\">Note: " + esc(note) + "</p>\n";
  h += "<h2>Clearance timelines</h2>\n";
  std::map<std::string, std::vector<int>> groups;
  for (std::size_t p = 0; p < run.scene->pairs().size(); ++p) groups[pairGroup(run, int(p))].push_back(int(p));
  for (const auto& [group, pairs] : groups) h += timelineSvg(run, group, pairs) + "\n";
  h += "<h2>Events</h2>\n<table id=\"events\"><tr><th>#</th><th>kind</th><th>start (s)</th><th>end (s)</th>"
       "<th>min clearance (mm)</th><th>time of min (s)</th><th>a</th><th>b</th><th>witness a</th><th>witness b</th></tr>\n";
  auto p3 = [](const Eigen::Vector3d& v) { return num(v.x(), 3) + ", " + num(v.y(), 3) + ", " + num(v.z(), 3); };
  for (std::size_t i = 0; i < run.events.size(); ++i) {
    const InterferenceEvent& e = run.events[i];
    h += "<tr><td>" + std::to_string(i + 1) + "</td><td>" + toString(e.kind) + "</td><td>" + num(e.start_s, 3) + "</td><td>" +
         num(e.end_s, 3) + "</td><td>" + num(e.min_clearance_m * 1000.0, 1) + "</td><td>" + num(e.time_of_min_s, 3) +
         "</td><td>" + toString(e.a.kind) + " " + esc(e.a.name) + "</td><td>" + toString(e.b.kind) + " " + esc(e.b.name) +
         "</td><td>" + p3(e.witness_a) + "</td><td>" + p3(e.witness_b) + "</td></tr>\n";
  }
  if (run.events.empty()) h += "<tr><td colspan=\"10\">no events: every checked pair stays above the safety margin</td></tr>\n";
  h += "</table>\n";
  if (!in.ropes.ropes.empty()) {
    h += "<h2>Ropes</h2>\n<table id=\"ropes\"><tr><th>id</th><th>name</th><th>max strain</th><th>min bend radius (m)</th>"
         "<th>limit (m)</th></tr>\n";
    for (const CheckRope& r : in.ropes.ropes) {
      h += "<tr><td>" + std::to_string(r.harness_id) + "</td><td>" + esc(r.name) + "</td><td>" + num(r.max_strain, 4) +
           "</td><td>" + num(r.min_bend_radius_m, 3) + "</td><td>" + num(r.bend_radius_limit_m, 3) + "</td></tr>\n";
    }
    h += "</table>\n";
  }
  h += "<h2>The cell at the worst moment</h2>\n" + sceneSvg(run) + "\n</body></html>\n";
  return h;
}

}  // namespace twin::app
