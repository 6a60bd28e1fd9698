// robot_twin.urdf writer (internal/twin_urdf.h). The source URDF is re-read with urdfdom (the
// loader already accepted it), so every element of the URDF spec that urdfdom keeps is written back:
// <link> with <inertial>, <visual> and <collision> (origin, geometry, material), <joint> with origin,
// axis, limit, dynamics, safety_controller, calibration and mimic, and the robot's <material>s.
// Elements urdfdom drops (transmissions, gazebo tags) are not part of the twin.
#include "twin/app/internal/twin_urdf.h"

#include <urdf_parser/urdf_parser.h>

#include <charconv>
#include <cmath>
#include <map>
#include <set>

#include "twin/core/atomic_file.h"
#include "twin/core/config_node.h"
#include "twin/core/error.h"
#include "twin/core/internal/text_input.h"
#include "twin/core/mesh_path_resolver.h"

namespace twin::app {
namespace {
namespace fs = std::filesystem;

std::string num(double v) { return internal::formatDouble(v == 0.0 ? 0.0 : v); }

std::string escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default: out += c;
    }
  }
  return out;
}

// XML comments may not hold "--" (XML 1.0, section 2.5).
std::string commentSafe(std::string s) {
  for (std::size_t at; (at = s.find("--")) != std::string::npos;) s.replace(at, 2, "- -");
  return s;
}

std::string xyzRpy(const Eigen::Vector3d& xyz, const Eigen::Vector3d& rpy) {
  return "xyz=\"" + num(xyz.x()) + " " + num(xyz.y()) + " " + num(xyz.z()) + "\" rpy=\"" + num(rpy.x()) + " " +
         num(rpy.y()) + " " + num(rpy.z()) + "\"";
}

std::string origin(const urdf::Pose& p) {
  double r = 0, pi = 0, y = 0;
  p.rotation.getRPY(r, pi, y);
  return "<origin " + xyzRpy({p.position.x, p.position.y, p.position.z}, {r, pi, y}) + "/>";
}

std::string vec(const urdf::Vector3& v) { return num(v.x) + " " + num(v.y) + " " + num(v.z); }

// urdfdom keeps colours as float: the shortest text of the float (0.22, not 0.2199999988).
std::string numFloat(float v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v == 0.0f ? 0.0f : v);
  return std::string(buf, r.ptr);
}

std::string colorText(const urdf::Color& c) {
  return numFloat(c.r) + " " + numFloat(c.g) + " " + numFloat(c.b) + " " + numFloat(c.a);
}

std::string materialBody(const urdf::Material& m) {
  std::string s;
  s += "<color rgba=\"" + colorText(m.color) + "\"/>";
  if (!m.texture_filename.empty()) s += "<texture filename=\"" + escape(m.texture_filename) + "\"/>";
  return s;
}

// Where a mesh URI goes under meshes/<robot>/: the path it names inside its package or the URDF
// folder (the resolver has already refused ".." and escapes), the bare file name for absolute ones.
std::string meshTarget(const std::string& uri, const fs::path& resolved) {
  std::string rest = uri;
  if (rest.rfind("package://", 0) == 0) {
    rest = rest.substr(10);
  } else if (rest.rfind("file://", 0) == 0 || (!rest.empty() && rest[0] == '/')) {
    rest = resolved.filename().string();
  }
  if (rest.empty() || rest.find('%') != std::string::npos) rest = resolved.filename().string();
  return rest;
}

class UrdfWriter {
 public:
  UrdfWriter(const TwinUrdfRequest& r, const urdf::ModelInterface& model)
      : req_(r), model_(model), resolver_(r.model->source_file, r.search_roots) {}

  TwinUrdf write() {
    const RobotModel& rm = *req_.model;
    const std::string root = rm.links[std::size_t(rm.root_link)].name;
    std::string& x = out_.xml;
    x += "<?xml version=\"1.0\"?>\n";
    x += "<!-- HarnessTwin robot twin (twin build): " + commentSafe(rm.name) + " from " +
         commentSafe(fs::absolute(rm.source_file).string()) + "\n";
    x += "     as robot '" + commentSafe(req_.robot) + "' at its fitted placement in the scan (world) frame.\n";
    x += "     Fitted joint angles (the state the scan shows; the URDF itself keeps every joint free):\n";
    const std::vector<std::string> names = rm.jointNames();
    const std::set<std::string> hidden(req_.unobservable_joints.begin(), req_.unobservable_joints.end());
    for (int k = 0; k < rm.dof(); ++k) {
      const Joint& j = rm.joints[std::size_t(rm.actuated_joints[std::size_t(k)])];
      const double v = k < req_.q.size() ? req_.q[k] : 0.0;
      x += "       " + commentSafe(names[std::size_t(k)]) + ": ";
      if (j.type == JointType::kPrismatic) {
        x += num(v) + " m (" + internal::formatForMessage(v * 1000.0, 8) + " mm)";
      } else {
        x += num(v) + " rad (" + internal::formatForMessage(v * 180.0 / M_PI, 8) + " deg)";
      }
      if (hidden.count(names[std::size_t(k)])) x += "  unobservable in the scan";
      x += "\n";
    }
    x += "-->\n";
    x += "<robot name=\"" + escape(rm.name) + "\" xmlns:twin=\"https://harnesstwin.invalid/urdf\">\n";
    for (const auto& [name, m] : model_.materials_) {
      if (!m) continue;
      x += "  <material name=\"" + escape(name) + "\">" + materialBody(*m) + "</material>\n";
    }
    x += "  <link name=\"world\"/>\n";
    const Eigen::Vector3d rpy = rpyFromRotation(req_.T_world_base.linear());
    x += "  <joint name=\"world_to_" + escape(root) + "\" type=\"fixed\">\n";
    x += "    <parent link=\"world\"/>\n    <child link=\"" + escape(root) + "\"/>\n";
    x += "    <origin " + xyzRpy(req_.T_world_base.translation(), rpy) + "/>\n  </joint>\n";
    for (const Link& l : rm.links) writeLink(l.name);
    for (const Joint& j : rm.joints) writeJoint(j);
    for (const TwinUrdfPiece& p : req_.pieces) writePiece(p);
    x += "</robot>\n";
    return std::move(out_);
  }

 private:
  std::string mesh(const urdf::Mesh& m, const std::string& where) {
    const fs::path src = resolver_.resolve(m.filename, where);
    auto it = copied_.find(src);
    if (it == copied_.end()) {
      std::string rel = "meshes/" + req_.robot + "/" + meshTarget(m.filename, src);
      // Two sources with one target name: the later gets a numbered name.
      for (int k = 2; used_.count(rel); ++k) {
        const fs::path p(rel);
        rel = (p.parent_path() / (p.stem().string() + "_" + std::to_string(k) + p.extension().string())).string();
      }
      used_.insert(rel);
      out_.meshes.emplace_back(src, rel);
      it = copied_.emplace(src, rel).first;
    }
    std::string s = "<mesh filename=\"" + escape(it->second) + "\"";
    if (m.scale.x != 1.0 || m.scale.y != 1.0 || m.scale.z != 1.0) s += " scale=\"" + vec(m.scale) + "\"";
    return s + "/>";
  }

  std::string geometry(const urdf::GeometrySharedPtr& g, const std::string& where) {
    if (!g) return "";
    switch (g->type) {
      case urdf::Geometry::BOX:
        return "<box size=\"" + vec(static_cast<const urdf::Box&>(*g).dim) + "\"/>";
      case urdf::Geometry::CYLINDER: {
        const auto& c = static_cast<const urdf::Cylinder&>(*g);
        return "<cylinder radius=\"" + num(c.radius) + "\" length=\"" + num(c.length) + "\"/>";
      }
      case urdf::Geometry::SPHERE:
        return "<sphere radius=\"" + num(static_cast<const urdf::Sphere&>(*g).radius) + "\"/>";
      case urdf::Geometry::MESH:
        return mesh(static_cast<const urdf::Mesh&>(*g), where);
    }
    return "";
  }

  void writeLink(const std::string& name) {
    const urdf::LinkConstSharedPtr l = model_.getLink(name);
    if (!l) throw InternalError("urdfdom lost link '" + name + "'");
    std::string& x = out_.xml;
    const std::string where = "<link name=\"" + name + "\">";
    x += "  <link name=\"" + escape(name) + "\">\n";
    if (l->inertial) {
      const urdf::Inertial& i = *l->inertial;
      x += "    <inertial>" + origin(i.origin) + "<mass value=\"" + num(i.mass) + "\"/><inertia ixx=\"" + num(i.ixx) +
           "\" ixy=\"" + num(i.ixy) + "\" ixz=\"" + num(i.ixz) + "\" iyy=\"" + num(i.iyy) + "\" iyz=\"" + num(i.iyz) +
           "\" izz=\"" + num(i.izz) + "\"/></inertial>\n";
    }
    for (const urdf::VisualSharedPtr& v : l->visual_array) {
      if (!v) continue;
      x += "    <visual" + (v->name.empty() ? std::string() : " name=\"" + escape(v->name) + "\"") + ">" +
           origin(v->origin) + "<geometry>" + geometry(v->geometry, where + " <visual>") + "</geometry>";
      if (!v->material_name.empty() && model_.getMaterial(v->material_name)) {
        x += "<material name=\"" + escape(v->material_name) + "\"/>";
      } else if (v->material) {
        x += "<material name=\"" + escape(v->material->name) + "\">" + materialBody(*v->material) + "</material>";
      }
      x += "</visual>\n";
    }
    for (const urdf::CollisionSharedPtr& c : l->collision_array) {
      if (!c) continue;
      x += "    <collision" + (c->name.empty() ? std::string() : " name=\"" + escape(c->name) + "\"") + ">" +
           origin(c->origin) + "<geometry>" + geometry(c->geometry, where + " <collision>") + "</geometry></collision>\n";
    }
    x += "  </link>\n";
  }

  void writeJoint(const Joint& rj) {
    const urdf::JointConstSharedPtr j = model_.getJoint(rj.name);
    if (!j) throw InternalError("urdfdom lost joint '" + rj.name + "'");
    const char* type = "fixed";
    switch (j->type) {
      case urdf::Joint::REVOLUTE: type = "revolute"; break;
      case urdf::Joint::CONTINUOUS: type = "continuous"; break;
      case urdf::Joint::PRISMATIC: type = "prismatic"; break;
      case urdf::Joint::FLOATING: type = "floating"; break;
      case urdf::Joint::PLANAR: type = "planar"; break;
      default: type = "fixed";
    }
    std::string& x = out_.xml;
    x += "  <joint name=\"" + escape(j->name) + "\" type=\"" + type + "\">\n";
    x += "    <parent link=\"" + escape(j->parent_link_name) + "\"/>\n    <child link=\"" + escape(j->child_link_name) + "\"/>\n";
    x += "    " + origin(j->parent_to_joint_origin_transform) + "\n";
    if (j->type != urdf::Joint::FIXED) x += "    <axis xyz=\"" + vec(j->axis) + "\"/>\n";
    if (j->limits) {
      const urdf::JointLimits& l = *j->limits;
      x += "    <limit";
      if (j->type != urdf::Joint::CONTINUOUS) x += " lower=\"" + num(l.lower) + "\" upper=\"" + num(l.upper) + "\"";
      x += " effort=\"" + num(l.effort) + "\" velocity=\"" + num(l.velocity) + "\"/>\n";
    }
    if (rj.moves() && rj.limits.acceleration > 0.0) {
      x += "    <twin:acceleration value=\"" + num(rj.limits.acceleration) + "\"/>\n";
    }
    if (j->dynamics) {
      x += "    <dynamics damping=\"" + num(j->dynamics->damping) + "\" friction=\"" + num(j->dynamics->friction) + "\"/>\n";
    }
    if (j->safety) {
      const urdf::JointSafety& s = *j->safety;
      x += "    <safety_controller soft_lower_limit=\"" + num(s.soft_lower_limit) + "\" soft_upper_limit=\"" +
           num(s.soft_upper_limit) + "\" k_position=\"" + num(s.k_position) + "\" k_velocity=\"" + num(s.k_velocity) +
           "\"/>\n";
    }
    if (j->calibration && (j->calibration->rising || j->calibration->falling)) {
      x += "    <calibration";
      if (j->calibration->rising) x += " rising=\"" + num(*j->calibration->rising) + "\"";
      if (j->calibration->falling) x += " falling=\"" + num(*j->calibration->falling) + "\"";
      x += "/>\n";
    }
    if (j->mimic) {
      x += "    <mimic joint=\"" + escape(j->mimic->joint_name) + "\" multiplier=\"" + num(j->mimic->multiplier) +
           "\" offset=\"" + num(j->mimic->offset) + "\"/>\n";
    }
    x += "  </joint>\n";
  }

  void writePiece(const TwinUrdfPiece& p) {
    std::string& x = out_.xml;
    const std::string geom = "<origin xyz=\"0 0 0\" rpy=\"0 0 0\"/><geometry><mesh filename=\"" + escape(p.mesh) + "\"/></geometry>";
    x += "  <link name=\"" + escape(p.name) + "\">\n";
    x += "    <visual>" + geom + "<material name=\"harness\"><color rgba=\"0.9 0.45 0.1 1\"/></material></visual>\n";
    x += "    <collision>" + geom + "</collision>\n  </link>\n";
    x += "  <joint name=\"" + escape(p.link) + "_to_" + escape(p.name) + "\" type=\"fixed\">\n";
    x += "    <parent link=\"" + escape(p.link) + "\"/>\n    <child link=\"" + escape(p.name) + "\"/>\n";
    x += "    <origin xyz=\"0 0 0\" rpy=\"0 0 0\"/>\n  </joint>\n";
  }

  const TwinUrdfRequest& req_;
  const urdf::ModelInterface& model_;
  MeshPathResolver resolver_;
  TwinUrdf out_;
  std::map<fs::path, std::string> copied_;
  std::set<std::string> used_;
};

}  // namespace

TwinUrdf twinUrdf(const TwinUrdfRequest& r) {
  if (!r.model) throw InternalError("twinUrdf: no model");
  const RobotModel& rm = *r.model;
  const std::string file = rm.source_file;
  const std::string xml = internal::readTextFile(file);
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(xml);
  if (!model) throw InputError(file, "<robot>", "URDF", "a URDF urdfdom accepts", "urdfdom rejected it");
  std::set<std::string> links;
  for (const Link& l : rm.links) links.insert(l.name);
  if (links.count("world")) {
    throw InputError(file, "<link name=\"world\">", "link name",
                     "a robot without a link named world (the twin URDF adds the world link)", "world");
  }
  for (const TwinUrdfPiece& p : r.pieces) {
    if (links.count(p.name)) {
      throw InputError(file, "<link name=\"" + p.name + "\">", "link name",
                       "no link named like a harness piece of the twin", p.name);
    }
    if (!links.count(p.link)) throw InternalError("twinUrdf: harness piece on unknown link " + p.link);
  }
  std::vector<std::filesystem::path> roots = r.search_roots;
  for (const auto& p : packagePathFromEnvironment()) roots.push_back(p);
  TwinUrdfRequest with_roots = r;
  with_roots.search_roots = roots;
  return UrdfWriter(with_roots, *model).write();
}

void writeTwinUrdf(const TwinUrdf& urdf, const fs::path& dir, const std::string& urdf_name) {
  for (const auto& [src, rel] : urdf.meshes) {
    const fs::path dst = dir / rel;
    fs::create_directories(dst.parent_path());
    std::error_code ec;
    fs::copy_file(src, dst, fs::copy_options::overwrite_existing, ec);
    if (ec) throw InputError(dst.string(), "", "mesh copy", "a copy of " + src.string(), ec.message());
  }
  writeFileAtomically(dir / urdf_name, urdf.xml);
}

}  // namespace twin::app
