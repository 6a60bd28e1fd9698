#include "sim/synth_config.h"

#include <cmath>

#include "twin/core/config_node.h"
#include "twin/core/error.h"
#include "twin/core/mesh_io.h"
#include "twin/core/mesh_primitives.h"

namespace twin::sim {
namespace {

constexpr double kDeg = M_PI / 180.0;

ScanMaterial readMaterial(const ConfigNode* node, ScanMaterial fallback) {
  if (!node) return fallback;
  node->requireMap();
  node->checkKnownKeys({"color", "reflectance"});
  if (const ConfigNode* c = node->find("color")) {
    const std::vector<double> rgb = c->asDoubles(3);
    for (int k = 0; k < 3; ++k) {
      if (rgb[k] < 0 || rgb[k] > 255) throw c->error("colour components 0..255", std::to_string(rgb[k]));
      fallback.color[std::size_t(k)] = std::uint8_t(std::lround(rgb[k]));
    }
  }
  if (const ConfigNode* r = node->find("reflectance")) {
    const double v = r->asDouble();
    if (v < 0 || v > 1) throw r->error("a reflectance in 0..1", std::to_string(v));
    fallback.reflectance = v;
  }
  return fallback;
}

double positive(const ConfigNode& node, double lo, double hi, const std::string& what) {
  const double v = node.asDouble();
  if (!(v >= lo && v <= hi)) {
    throw node.error(what + " in " + std::to_string(lo) + ".." + std::to_string(hi), std::to_string(v));
  }
  return v;
}

// A table: top plate on four legs, origin at the floor centre under the top.
Mesh makeTable(const ConfigNode& n) {
  n.checkKnownKeys({"size", "height", "top_thickness", "leg_width"});
  const std::vector<double> size = n.at("size").asDoubles(2);
  const double height = positive(n.at("height"), 0.1, 5.0, "a height (m)");
  const double top = n.has("top_thickness") ? positive(n.at("top_thickness"), 0.005, 0.5, "a thickness (m)") : 0.04;
  const double leg = n.has("leg_width") ? positive(n.at("leg_width"), 0.01, 0.5, "a width (m)") : 0.06;
  if (size[0] <= 2 * leg || size[1] <= 2 * leg) throw n.at("size").error("a top wider than two legs", "too small");
  Mesh m = makeBox({size[0], size[1], top}).transformed(
      Eigen::Isometry3d(Eigen::Translation3d(0, 0, height - top / 2)));
  for (int sx : {-1, 1}) {
    for (int sy : {-1, 1}) {
      const Eigen::Vector3d c(sx * (size[0] / 2 - leg), sy * (size[1] / 2 - leg), (height - top) / 2);
      m.append(makeBox({leg, leg, height - top}).transformed(Eigen::Isometry3d(Eigen::Translation3d(c))));
    }
  }
  return m;
}

// A safety fence: square posts, top and bottom rails and a wire mesh of thin bars between them
// (TLS sees through the mesh holes, which is what makes fences hard for real pipelines).
Mesh makeFence(const ConfigNode& n) {
  n.checkKnownKeys({"from", "to", "height", "post_spacing", "mesh_pitch", "bar_radius"});
  const std::vector<double> a = n.at("from").asDoubles(2), b = n.at("to").asDoubles(2);
  const double height = n.has("height") ? positive(n.at("height"), 0.3, 5.0, "a height (m)") : 2.0;
  const double spacing = n.has("post_spacing") ? positive(n.at("post_spacing"), 0.3, 10.0, "a spacing (m)") : 1.5;
  const double pitch = n.has("mesh_pitch") ? positive(n.at("mesh_pitch"), 0.01, 1.0, "a pitch (m)") : 0.05;
  const double bar = n.has("bar_radius") ? positive(n.at("bar_radius"), 0.0005, 0.05, "a radius (m)") : 0.002;
  const Eigen::Vector3d p0(a[0], a[1], 0), p1(b[0], b[1], 0);
  const double len = (p1 - p0).norm();
  if (len < 0.3) throw n.at("to").error("a fence at least 0.3 m long", std::to_string(len) + " m");
  if (len / pitch > 2000 || height / pitch > 500) throw n.at("mesh_pitch").error("fewer than 2000 bars", "a finer mesh");
  const Eigen::Vector3d dir = (p1 - p0) / len;
  const double yaw = std::atan2(dir.y(), dir.x());
  const Eigen::Isometry3d T(Eigen::Translation3d(p0) * Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
  Mesh local;
  const double post = 0.05, rail = 0.03, gap = 0.1;
  const int posts = std::max(2, int(std::ceil(len / spacing)) + 1);
  for (int i = 0; i < posts; ++i) {
    const double x = len * i / (posts - 1);
    local.append(makeBox({post, post, height}).transformed(Eigen::Isometry3d(Eigen::Translation3d(x, 0, height / 2))));
  }
  for (double z : {gap, height - rail / 2}) {
    local.append(makeBox({len, rail, rail}).transformed(Eigen::Isometry3d(Eigen::Translation3d(len / 2, 0, z))));
  }
  const double z0 = gap + rail / 2, z1 = height - rail;
  for (double x = pitch; x < len - pitch / 2; x += pitch) {
    Mesh m = makeCylinder(bar, z1 - z0, 6);
    local.append(m.transformed(Eigen::Isometry3d(Eigen::Translation3d(x, 0, (z0 + z1) / 2))));
  }
  for (double z = z0 + pitch; z < z1 - pitch / 2; z += pitch) {
    Mesh m = makeCylinder(bar, len, 6);
    const Eigen::Isometry3d R(Eigen::Translation3d(len / 2, 0, z) * Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY()));
    local.append(m.transformed(R));
  }
  return local.transformed(T);
}

EnvironmentObject readObject(const ConfigNode& n, const CellConfig& cell) {
  n.requireMap();
  n.checkKnownKeys({"name", "box", "cylinder", "sphere", "table", "fence", "mesh", "pose", "material"});
  EnvironmentObject obj;
  obj.name = n.at("name").asString();
  obj.line = n.line;
  const Eigen::Isometry3d pose = n.has("pose") ? readPose(n.at("pose")) : Eigen::Isometry3d::Identity();
  int shapes = 0;
  for (const char* k : {"box", "cylinder", "sphere", "table", "fence", "mesh"}) shapes += n.has(k);
  if (shapes != 1) throw n.error("exactly one of box, cylinder, sphere, table, fence, mesh", std::to_string(shapes) + " shapes");
  ScanMaterial fallback{{150, 150, 150}, 0.5};
  if (const ConfigNode* s = n.find("box")) {
    s->checkKnownKeys({"size"});
    const Eigen::Vector3d size = s->at("size").asVector3();
    if ((size.array() <= 0).any()) throw s->at("size").error("positive sizes", "a size <= 0");
    obj.mesh = makeBox(size);
  } else if (const ConfigNode* c = n.find("cylinder")) {
    c->checkKnownKeys({"radius", "length"});
    obj.mesh = makeCylinder(positive(c->at("radius"), 1e-3, 50, "a radius (m)"),
                            positive(c->at("length"), 1e-3, 100, "a length (m)"), 48);
  } else if (const ConfigNode* sp = n.find("sphere")) {
    sp->checkKnownKeys({"radius"});
    obj.mesh = makeSphere(positive(sp->at("radius"), 1e-3, 50, "a radius (m)"), 40, 20);
  } else if (const ConfigNode* t = n.find("table")) {
    obj.mesh = makeTable(*t);
    fallback = {{160, 130, 90}, 0.45};
  } else if (const ConfigNode* f = n.find("fence")) {
    obj.mesh = makeFence(*f);
    fallback = {{230, 200, 20}, 0.6};
  } else if (const ConfigNode* m = n.find("mesh")) {
    m->checkKnownKeys({"file", "scale"});
    const ConfigNode& file = m->at("file");
    std::filesystem::path p = file.asString();
    if (p.is_relative()) p = cell.folder / p;
    try {
      obj.mesh = importMesh(p).mesh;
    } catch (const InputError& e) {
      throw file.error("a readable mesh", e.what());
    }
    if (m->has("scale")) obj.mesh.scale(Eigen::Vector3d::Constant(positive(m->at("scale"), 1e-6, 1e6, "a scale")));
  }
  obj.mesh.transform(pose);
  obj.material = readMaterial(n.find("material"), fallback);
  return obj;
}

HarnessRoute readRoute(const ConfigNode& route, double radius, long line) {
  route.requireSequence();
  HarnessRoute r;
  r.radius_m = radius;
  r.line = line;
  for (const ConfigNode& p : route.items) r.waypoints.push_back(p.asVector3());
  if (r.waypoints.size() < 2) throw route.error("a route of at least 2 waypoints", std::to_string(r.waypoints.size()));
  for (std::size_t i = 1; i < r.waypoints.size(); ++i) {
    if ((r.waypoints[i] - r.waypoints[i - 1]).norm() < 1e-4) {
      throw route.items[i].error("waypoints at least 0.1 mm apart", "a repeated waypoint");
    }
  }
  return r;
}

double readRadius(const ConfigNode& n) {
  return positive(n, 0.0005, 0.15, "a harness radius (m)");
}

HarnessSpec readHarness(const ConfigNode& n, const CellConfig& cell) {
  n.requireMap();
  HarnessSpec h;
  h.name = n.at("name").asString();
  h.line = n.line;
  const std::string kind = n.at("kind").asString();
  h.material = readMaterial(n.find("material"), h.material);
  if (kind == "static") {
    n.checkKnownKeys({"name", "kind", "robot", "link", "radius_m", "route", "branches", "snap_to_surface", "material"});
    h.kind = HarnessSpec::Kind::kStatic;
    h.robot = n.at("robot").asString();
    if (cell.robotIndex(h.robot) < 0) throw n.at("robot").error("a robot of the cell", h.robot);
    h.link = n.at("link").asString();
    h.radius_m = readRadius(n.at("radius_m"));
    h.snap_to_surface = n.getBool("snap_to_surface", true);
    h.routes.push_back(readRoute(n.at("route"), h.radius_m, n.at("route").line));
    if (const ConfigNode* b = n.find("branches")) {
      b->requireSequence();
      for (const ConfigNode& br : b->items) {
        br.requireMap();
        br.checkKnownKeys({"radius_m", "route"});
        const double r = br.has("radius_m") ? readRadius(br.at("radius_m")) : h.radius_m;
        h.routes.push_back(readRoute(br.at("route"), r, br.line));
      }
    }
  } else if (kind == "dynamic") {
    n.checkKnownKeys({"name", "kind", "from", "to", "length_m", "radius_m", "branches", "material"});
    h.kind = HarnessSpec::Kind::kDynamic;
    h.from_clamp = n.at("from").asString();
    h.to_clamp = n.at("to").asString();
    auto findClamp = [&](const std::string& name, const ConfigNode& at) -> const ClampConfig& {
      for (const ClampConfig& c : cell.clamps) {
        if (c.name == name) return c;
      }
      throw at.error("a clamp of the cell", name);
    };
    const ClampConfig& a = findClamp(h.from_clamp, n.at("from"));
    findClamp(h.to_clamp, n.at("to"));
    if (h.from_clamp == h.to_clamp) throw n.at("to").error("a clamp other than `from`", h.to_clamp);
    h.robot = a.robot;
    h.length_m = positive(n.at("length_m"), 0.05, 20.0, "a length (m)");
    h.radius_m = readRadius(n.at("radius_m"));
    if (const ConfigNode* b = n.find("branches")) {
      b->requireSequence();
      for (const ConfigNode& br : b->items) {
        br.requireMap();
        br.checkKnownKeys({"at", "to", "length_m", "radius_m"});
        DynamicBranch d;
        d.line = br.line;
        d.at_fraction = positive(br.at("at"), 0.02, 0.98, "a fraction of the trunk length");
        d.to_clamp = br.at("to").asString();
        findClamp(d.to_clamp, br.at("to"));
        d.length_m = positive(br.at("length_m"), 0.05, 20.0, "a length (m)");
        d.radius_m = br.has("radius_m") ? readRadius(br.at("radius_m")) : h.radius_m;
        h.dynamic_branches.push_back(d);
      }
    }
  } else {
    throw n.at("kind").error("static, dynamic or cable", kind);
  }
  return h;
}

// A cable on an assembly board (kind: cable, see synth_config.h): a route of x, y waypoints at
// board_z, connectors at both ends.
BoardCableSpec readBoardCable(const ConfigNode& n) {
  n.checkKnownKeys({"name", "kind", "radius_m", "board_z", "route", "material", "connector"});
  BoardCableSpec c;
  c.name = n.at("name").asString();
  c.line = n.line;
  c.radius_m = readRadius(n.at("radius_m"));
  c.board_z = n.at("board_z").asDouble();
  c.material = readMaterial(n.find("material"), c.material);
  const ConfigNode& route = n.at("route");
  route.requireSequence();
  for (const ConfigNode& p : route.items) {
    const std::vector<double> xy = p.asDoubles(2);
    c.route.emplace_back(xy[0], xy[1]);
    if (c.route.size() > 1 && (c.route.back() - c.route[c.route.size() - 2]).norm() < 1e-4) {
      throw p.error("waypoints at least 0.1 mm apart", "a repeated waypoint");
    }
  }
  if (c.route.size() < 2) throw route.error("a route of at least 2 waypoints", std::to_string(c.route.size()));
  if (const ConfigNode* con = n.find("connector")) {
    con->requireMap();
    con->checkKnownKeys({"size", "color"});
    if (const ConfigNode* size = con->find("size")) {
      c.connector_size = size->asVector3();
      if ((c.connector_size.array() < 0).any() || (c.connector_size.x() > 0 && c.connector_size.z() <= 2 * c.radius_m)) {
        throw size->error("non-negative sizes (0 length: no connector), a height above the cable", "another size");
      }
    }
    if (const ConfigNode* col = con->find("color")) {
      const std::vector<double> rgb = col->asDoubles(3);
      for (int k = 0; k < 3; ++k) {
        if (rgb[k] < 0 || rgb[k] > 255) throw col->error("colour components 0..255", std::to_string(rgb[k]));
        c.connector_color[std::size_t(k)] = std::uint8_t(std::lround(rgb[k]));
      }
    }
  }
  return c;
}

// scanner: {kind: stereo_depth, ...} (synth_config.h).
BeforeAfterCamera readStereoCamera(const ConfigNode& n) {
  n.requireMap();
  n.checkKnownKeys({"kind", "image", "horizontal_fov_deg", "depth_range_m", "baseline_mm", "disparity_sigma_px",
                    "native_width", "flying_pixel_probability", "color_sigma", "ambient", "pose_change"});
  const std::string kind = n.at("kind").asString();
  if (kind != "stereo_depth") throw n.at("kind").error("stereo_depth (laser scanners need no scanner: section)", kind);
  BeforeAfterCamera cam;
  cam.line = n.line;
  StereoDepthCameraModel& m = cam.model;
  if (const ConfigNode* image = n.find("image")) {
    const std::vector<double> wh = image->asDoubles(2);
    if (!(wh[0] >= 16 && wh[0] <= 4096 && wh[1] >= 16 && wh[1] <= 4096 && wh[0] == std::floor(wh[0]) &&
          wh[1] == std::floor(wh[1]))) {
      throw image->error("whole pixel counts 16..4096", "another size");
    }
    m.width = std::int32_t(wh[0]);
    m.height = std::int32_t(wh[1]);
  }
  if (const ConfigNode* f = n.find("horizontal_fov_deg")) m.horizontal_fov_deg = positive(*f, 5, 160, "a field of view (deg)");
  if (const ConfigNode* r = n.find("depth_range_m")) {
    const std::vector<double> v = r->asDoubles(2);
    if (!(v[0] > 0 && v[1] > v[0] && v[1] <= 20)) throw r->error("[min, max] with 0 < min < max <= 20 m", "another range");
    m.min_depth_m = v[0];
    m.max_depth_m = v[1];
  }
  if (const ConfigNode* b = n.find("baseline_mm")) m.baseline_m = positive(*b, 1, 1000, "a baseline (mm)") * 1e-3;
  if (const ConfigNode* d = n.find("disparity_sigma_px")) m.disparity_sigma_px = positive(*d, 0, 10, "a disparity noise (px)");
  if (const ConfigNode* w = n.find("native_width")) m.native_width = std::int32_t(positive(*w, 16, 8192, "a pixel count"));
  if (const ConfigNode* p = n.find("flying_pixel_probability")) m.flying_pixel_probability = positive(*p, 0, 1, "a probability");
  if (const ConfigNode* c = n.find("color_sigma")) m.color_sigma = positive(*c, 0, 50, "a colour noise (8-bit levels)");
  if (const ConfigNode* a = n.find("ambient")) m.ambient = positive(*a, 0, 1, "an ambient share");
  if (const ConfigNode* pc = n.find("pose_change")) cam.pose_change = readPose(*pc);
  return cam;
}

ScannerStation readStation(const ConfigNode& n, std::optional<Eigen::Vector3d>& out_look_at) {
  n.requireMap();
  n.checkKnownKeys({"name", "pose", "look_at", "azimuth_deg", "elevation_deg", "step_deg", "min_range_m", "max_range_m"});
  ScannerStation s;
  s.name = n.at("name").asString();
  s.T_world_scanner = readPose(n.at("pose"));
  if (const ConfigNode* look = n.find("look_at")) {
    // Azimuth 0 faces the target; the scanner stands upright (TLS are levelled).
    out_look_at = look->asVector3();
    const Eigen::Vector3d d = look->asVector3() - s.T_world_scanner.translation();
    if (d.head<2>().norm() < 1e-6) throw look->error("a target not straight above or below", "one");
    const Eigen::Vector3d t = s.T_world_scanner.translation();
    s.T_world_scanner = Eigen::Translation3d(t) * Eigen::AngleAxisd(std::atan2(d.y(), d.x()), Eigen::Vector3d::UnitZ());
  }
  if (const ConfigNode* a = n.find("azimuth_deg")) {
    const auto v = a->asDoubles(2);
    s.azimuth_min_deg = v[0];
    s.azimuth_max_deg = v[1];
  }
  if (const ConfigNode* e = n.find("elevation_deg")) {
    const auto v = e->asDoubles(2);
    s.elevation_min_deg = v[0];
    s.elevation_max_deg = v[1];
  }
  s.step_deg = n.getDouble("step_deg", 0.05);
  s.min_range_m = n.getDouble("min_range_m", s.min_range_m);
  s.max_range_m = n.getDouble("max_range_m", s.max_range_m);
  if (!(s.step_deg >= 0.005 && s.step_deg <= 5)) throw n.at("step_deg").error("0.005..5 deg", std::to_string(s.step_deg));
  if (!(s.azimuth_max_deg > s.azimuth_min_deg && s.azimuth_max_deg - s.azimuth_min_deg <= 360))
    throw n.error("azimuth_deg [min, max] with min < max, span <= 360", "another range");
  if (!(s.elevation_max_deg > s.elevation_min_deg && s.elevation_min_deg >= -90 && s.elevation_max_deg <= 90))
    throw n.error("elevation_deg [min, max] within -90..90, min < max", "another range");
  if (!(s.max_range_m > s.min_range_m && s.min_range_m >= 0)) throw n.error("0 <= min_range_m < max_range_m", "another range");
  const double cells = double(s.rows()) * double(s.cols());
  if (cells > 6e7) throw n.error("at most 6e7 grid cells per station (raise step_deg or narrow the field)", std::to_string(cells));
  return s;
}

}  // namespace

SynthConfig readSynthConfig(const CellConfig& cell) {
  SynthConfig out;
  // Truth state: every robot gets one (defaults: the rough base and neutral joints).
  const ConfigNode* truth = cell.extension("truth");
  if (truth) truth->requireMap();
  if (truth) {
    for (const auto& [name, node] : truth->entries) {
      if (cell.robotIndex(name) < 0) throw InputError(cell.file.string(), lineRef(node.key_line), "truth." + name, "a robot of the cell", name);
    }
  }
  for (const RobotConfig& r : cell.robots) {
    TruthRobotState t;
    t.robot = r.name;
    t.T_world_base = r.base;
    t.line = r.line;
    if (const ConfigNode* n = truth ? truth->find(r.name) : nullptr) {
      n->requireMap();
      n->checkKnownKeys({"base", "joints_deg"});
      t.line = n->line;
      if (const ConfigNode* b = n->find("base")) t.T_world_base = readPose(*b);
      if (const ConfigNode* j = n->find("joints_deg")) t.joints_deg = readJointDisplayMap(*j);
    }
    out.truth.push_back(std::move(t));
  }
  if (const ConfigNode* env = cell.extension("environment")) {
    env->requireSequence(true);
    for (const ConfigNode& n : env->items) out.environment.push_back(readObject(n, cell));
  }
  if (const ConfigNode* hs = cell.extension("harnesses")) {
    hs->requireSequence(true);
    std::vector<std::pair<std::string, long>> names;
    for (const ConfigNode& n : hs->items) {
      n.requireMap();
      if (n.has("kind") && n.at("kind").isScalar() && n.at("kind").asString() == "cable") {
        out.cables.push_back(readBoardCable(n));
      } else {
        out.harnesses.push_back(readHarness(n, cell));
      }
      names.emplace_back(n.at("name").asString(), n.line);
    }
    for (std::size_t i = 0; i < names.size(); ++i) {
      for (std::size_t j = 0; j < i; ++j) {
        if (names[i].first == names[j].first) {
          throw InputError(cell.file.string(), lineRef(names[i].second), "harnesses.name", "unique names", "a second " + names[i].first);
        }
      }
    }
  }
  if (const ConfigNode* scanner = cell.extension("scanner")) out.camera = readStereoCamera(*scanner);
  const ConfigNode* stations = cell.extension("scanner_stations");
  if (!stations || stations->items.empty()) {
    throw InputError(cell.file.string(), stations ? stations->where() : "", "scanner_stations", "at least one station", "none");
  }
  stations->requireSequence();
  for (const ConfigNode& n : stations->items) {
    StationSpec spec;
    spec.station = readStation(n, spec.look_at);
    spec.line = n.line;
    out.stations.push_back(std::move(spec));
  }
  if (const ConfigNode* noise = cell.extension("noise")) {
    noise->requireMap();
    noise->checkKnownKeys({"range_sigma_base_mm", "range_sigma_per_m_mm", "angular_jitter_deg",
                           "mixed_pixel_probability", "intensity_sigma", "surface_irregularity_mm"});
    ScannerNoise& z = out.noise;
    z.range_sigma_base_m = noise->getDouble("range_sigma_base_mm", z.range_sigma_base_m * 1e3) * 1e-3;
    z.range_sigma_per_m = noise->getDouble("range_sigma_per_m_mm", z.range_sigma_per_m * 1e3) * 1e-3;
    z.angular_jitter_deg = noise->getDouble("angular_jitter_deg", z.angular_jitter_deg);
    z.mixed_pixel_probability = noise->getDouble("mixed_pixel_probability", z.mixed_pixel_probability);
    z.intensity_sigma = noise->getDouble("intensity_sigma", z.intensity_sigma);
    out.surface_irregularity_m = noise->getDouble("surface_irregularity_mm", out.surface_irregularity_m * 1e3) * 1e-3;
    if (z.range_sigma_base_m < 0 || z.range_sigma_per_m < 0 || z.angular_jitter_deg < 0 || z.intensity_sigma < 0 ||
        z.mixed_pixel_probability < 0 || z.mixed_pixel_probability > 1 || out.surface_irregularity_m < 0 ||
        out.surface_irregularity_m > 0.02) {
      throw noise->error("non-negative noise figures, a probability in 0..1, irregularity <= 20 mm", "a value outside");
    }
  }
  return out;
}

}  // namespace twin::sim
