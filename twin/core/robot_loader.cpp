#include "twin/core/robot_loader.h"

#include <urdf_parser/urdf_parser.h>

#include <cmath>
#include <limits>
#include <map>
#include <memory>

#include "twin/core/error.h"
#include "twin/core/internal/text_input.h"
#include "twin/core/internal/urdf_outline.h"
#include "twin/core/mesh_io.h"
#include "twin/core/mesh_path_resolver.h"
#include "twin/core/mesh_primitives.h"

namespace twin {
namespace fs = std::filesystem;

namespace {

struct LoadedMesh {
  Mesh mesh;           // file units already converted, before <mesh scale> and <origin>
  std::string source;  // resolved path (or the filename as written)
};
// Called with the <mesh filename> as written and the element it came from.
using MeshLoader = std::function<LoadedMesh(const std::string& filename, const std::string& where)>;

Eigen::Isometry3d toIsometry(const urdf::Pose& pose) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  Eigen::Quaterniond q(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z);
  T.linear() = q.normalized().toRotationMatrix();
  T.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  return T;
}

JointType jointType(const std::string& type) {
  if (type == "revolute") return JointType::kRevolute;
  if (type == "continuous") return JointType::kContinuous;
  if (type == "prismatic") return JointType::kPrismatic;
  return JointType::kFixed;  // the outline admits nothing else
}

std::string shapeWhere(const internal::UrdfLinkOutline& link, const internal::UrdfShapeOutline& s) {
  return internal::elementWhere(s.shape_line, "link", link.name) + " <" + s.group + "> <geometry> <" +
         s.shape + ">";
}

// Tessellation of the URDF primitives; cylinders and spheres keep their radius within 0.5 % at
// 32 segments (cos(pi/32) = 0.9952), far below the 3 cm link-point distance of the fit.
Mesh primitiveMesh(const urdf::Geometry& g) {
  switch (g.type) {
    case urdf::Geometry::BOX: {
      const auto& b = static_cast<const urdf::Box&>(g);
      return makeBox(Eigen::Vector3d(b.dim.x, b.dim.y, b.dim.z));
    }
    case urdf::Geometry::CYLINDER: {
      const auto& c = static_cast<const urdf::Cylinder&>(g);
      return makeCylinder(c.radius, c.length, 32);
    }
    case urdf::Geometry::SPHERE:
      return makeSphere(static_cast<const urdf::Sphere&>(g).radius, 32, 16);
    case urdf::Geometry::MESH:
      break;
  }
  throw InternalError("primitiveMesh: not a primitive");
}

template <typename Shape>
void loadGeometry(LinkGeometry& out, const std::vector<std::shared_ptr<Shape>>& parsed,
                  const internal::UrdfLinkOutline& link,
                  const std::vector<internal::UrdfShapeOutline>& outline, const std::string& file,
                  const MeshLoader& loader) {
  if (parsed.size() != outline.size()) {
    // The outline mirrors urdfdom's rules; if urdfdom still dropped one, say where.
    throw InputError(file, internal::elementWhere(link.line, "link", link.name),
                     outline.empty() ? "geometry" : "<" + outline.front().group + ">",
                     std::to_string(outline.size()) + " parsed by urdfdom",
                     std::to_string(parsed.size()) + " (urdfdom dropped some; its log names why)");
  }
  for (std::size_t i = 0; i < parsed.size(); ++i) {
    const Shape& shape = *parsed[i];
    if (!shape.geometry) throw InternalError("urdfdom returned a shape without geometry");
    Mesh mesh;
    std::string source;
    if (shape.geometry->type == urdf::Geometry::MESH) {
      const auto& m = static_cast<const urdf::Mesh&>(*shape.geometry);
      LoadedMesh loaded = loader(m.filename, shapeWhere(link, outline[i]));
      mesh = std::move(loaded.mesh);
      source = std::move(loaded.source);
      mesh.scale(Eigen::Vector3d(m.scale.x, m.scale.y, m.scale.z));
    } else {
      mesh = primitiveMesh(*shape.geometry);
      source = outline[i].shape;
    }
    // <origin> places the geometry in the link frame (URDF spec, <visual>/<collision>).
    mesh.transform(toIsometry(shape.origin));
    out.mesh.append(mesh);
    out.sources.push_back(std::move(source));
  }
}

RobotModel buildModel(const std::string& xml, const std::string& file, const MeshLoader* loader,
                      bool load_visual) {
  internal::UrdfOutline outline = internal::outlineUrdf(xml, file);
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(xml);
  if (!model) {
    throw InputError(file, internal::elementWhere(outline.robot_line, "robot", outline.robot_name),
                     "URDF", "a URDF urdfdom accepts", "urdfdom rejected it (its log names why)");
  }
  RobotModel robot;
  robot.name = outline.robot_name;
  robot.source_file = file;
  robot.load_warnings = std::move(outline.warnings);

  // Links and joints in the depth-first order of the outline: parents before children.
  std::vector<int> link_index(outline.links.size(), -1), joint_index(outline.joints.size(), -1);
  for (std::size_t k = 0; k < outline.link_order.size(); ++k) link_index[outline.link_order[k]] = int(k);
  for (std::size_t k = 0; k < outline.joint_order.size(); ++k) joint_index[outline.joint_order[k]] = int(k);
  robot.links.resize(outline.links.size());
  for (std::size_t k = 0; k < robot.links.size(); ++k) {
    robot.links[k].name = outline.links[outline.link_order[k]].name;
  }
  robot.root_link = link_index[outline.root_link];

  const double inf = std::numeric_limits<double>::infinity();
  for (int oj : outline.joint_order) {
    const internal::UrdfJointOutline& o = outline.joints[oj];
    const urdf::JointConstSharedPtr uj = model->getJoint(o.name);
    if (!uj) throw InternalError("urdfdom lost joint '" + o.name + "'");
    Joint j;
    j.name = o.name;
    j.type = jointType(o.type);
    j.parent_link = link_index[o.parent_link];
    j.child_link = link_index[o.child_link];
    j.T_parent_joint = toIsometry(uj->parent_to_joint_origin_transform);
    const Eigen::Vector3d axis(uj->axis.x, uj->axis.y, uj->axis.z);
    // urdfdom neither normalises the axis nor rejects zero; the outline rejected zero axes of
    // moving joints.
    j.axis = axis.norm() > 0.0 ? Eigen::Vector3d(axis.normalized()) : Eigen::Vector3d::UnitX();
    if (uj->limits) {
      j.limits.lower = uj->limits->lower;
      j.limits.upper = uj->limits->upper;
      j.limits.velocity = uj->limits->velocity;
      j.limits.effort = uj->limits->effort;
    }
    if (j.type == JointType::kContinuous) {
      j.limits.lower = -inf;
      j.limits.upper = inf;
    } else if (j.type == JointType::kFixed) {
      j.limits.lower = j.limits.upper = 0.0;
    }
    j.limits.acceleration = o.acceleration.value_or(2.0 * j.limits.velocity);
    const int index = int(robot.joints.size());
    robot.links[j.child_link].parent_joint = index;
    robot.links[j.parent_link].child_joints.push_back(index);
    robot.joints.push_back(std::move(j));
  }

  // Mimics: chains flattened so that every source is actuated (q = m1 (m2 q_s + o2) + o1).
  for (int oj : outline.joint_order) {
    const internal::UrdfJointOutline& o = outline.joints[oj];
    if (o.mimic_source < 0) continue;
    Mimic mimic{-1, 1.0, 0.0};
    for (int s = oj; s >= 0 && outline.joints[s].mimic_source >= 0; s = outline.joints[s].mimic_source) {
      const urdf::JointConstSharedPtr us = model->getJoint(outline.joints[s].name);
      if (!us || !us->mimic) throw InternalError("urdfdom lost the mimic of '" + outline.joints[s].name + "'");
      mimic.offset += mimic.multiplier * us->mimic->offset;
      mimic.multiplier *= us->mimic->multiplier;
      mimic.joint = joint_index[outline.joints[s].mimic_source];
    }
    robot.joints[joint_index[oj]].mimic = mimic;
  }
  for (std::size_t k = 0; k < robot.joints.size(); ++k) {
    Joint& j = robot.joints[k];
    if (!j.actuated()) continue;
    j.q_index = int(robot.actuated_joints.size());
    robot.actuated_joints.push_back(int(k));
  }

  if (loader) {
    for (std::size_t k = 0; k < robot.links.size(); ++k) {
      const internal::UrdfLinkOutline& o = outline.links[outline.link_order[k]];
      const urdf::LinkConstSharedPtr ul = model->getLink(o.name);
      if (!ul) throw InternalError("urdfdom lost link '" + o.name + "'");
      if (load_visual) loadGeometry(robot.links[k].visual, ul->visual_array, o, o.visuals, file, *loader);
      loadGeometry(robot.links[k].collision, ul->collision_array, o, o.collisions, file, *loader);
    }
  }
  return robot;
}

// A mesh file's own error, with the URDF element that referenced it added to the place.
[[noreturn]] void rethrowWithReference(const InputError& e, const std::string& urdf,
                                       const std::string& where) {
  std::string place = e.where().empty() ? "" : e.where() + ", ";
  throw InputError(e.file(), place + "referenced by " + urdf + " " + where, e.field(), e.expected(),
                   e.found());
}

}  // namespace

RobotModel loadRobotModel(const fs::path& urdf_file, const RobotLoadOptions& options) {
  const std::string file = urdf_file.string();
  const std::string xml = internal::readTextFile(urdf_file);
  std::vector<fs::path> roots = options.search_roots;
  for (fs::path& r : packagePathFromEnvironment()) roots.push_back(std::move(r));
  const MeshPathResolver resolver(urdf_file, roots);
  // The same file may serve as visual and collision (KR 210 link_2): import it once.
  std::map<fs::path, Mesh> cache;
  const MeshLoader loader = [&](const std::string& filename, const std::string& where) {
    const fs::path path = resolver.resolve(filename, where);
    auto it = cache.find(path);
    if (it == cache.end()) {
      try {
        it = cache.emplace(path, importMesh(path).mesh).first;
      } catch (const InputError& e) {
        rethrowWithReference(e, file, where);
      }
    }
    return LoadedMesh{it->second, path.string()};
  };
  return buildModel(xml, file, options.load_meshes ? &loader : nullptr, options.load_visual);
}

RobotModel parseRobotModel(const std::string& urdf_xml, const std::string& name_for_errors,
                           const MeshResolver& resolve_mesh) {
  if (!resolve_mesh) return buildModel(urdf_xml, name_for_errors, nullptr, true);
  const MeshLoader loader = [&](const std::string& filename, const std::string& where) {
    Mesh mesh;
    try {
      mesh = resolve_mesh(filename);
      validateMesh(mesh, filename);
    } catch (const InputError& e) {
      if (e.file() == name_for_errors && e.where().empty()) {
        throw InputError(e.file(), where, e.field(), e.expected(), e.found());
      }
      rethrowWithReference(e, name_for_errors, where);
    }
    return LoadedMesh{std::move(mesh), filename};
  };
  return buildModel(urdf_xml, name_for_errors, &loader, true);
}

}  // namespace twin
