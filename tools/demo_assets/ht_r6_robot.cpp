// ht_r6's kinematics, limits, masses and its URDF text.
#include <charconv>
#include <cmath>
#include <numbers>
#include <string>

#include "demo_assets/ht_r6.h"
#include "twin/core/mesh_mass_properties.h"

namespace twin::demo {
namespace {

double deg(double d) { return d * std::numbers::pi / 180.0; }

// Shortest round-trip text of a value rounded to `digits` decimals (no locale, deterministic).
std::string num(double v, int digits = 9) {
  const double scale = std::pow(10.0, digits);
  double r = std::round(v * scale) / scale;
  if (r == 0.0) r = 0.0;  // no "-0"
  char buf[40];
  auto res = std::to_chars(buf, buf + sizeof buf, r);
  return std::string(buf, res.ptr);
}
// Shortest text that reads back as exactly v (joint limits, angles).
std::string exact(double v) {
  char buf[40];
  auto res = std::to_chars(buf, buf + sizeof buf, v == 0.0 ? 0.0 : v);
  return std::string(buf, res.ptr);
}
std::string vec(const Eigen::Vector3d& v, int digits = 9) {
  return num(v.x(), digits) + " " + num(v.y(), digits) + " " + num(v.z(), digits);
}

Eigen::Matrix3d rpyMatrix(const Eigen::Vector3d& rpy) {
  return (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

DemoJoint revolute(const std::string& name, const std::string& parent, const std::string& child,
                   const Eigen::Vector3d& xyz, const Eigen::Vector3d& axis, double lower_deg,
                   double upper_deg, double velocity_deg_s, double effort) {
  DemoJoint j;
  j.name = name;
  j.type = "revolute";
  j.parent = parent;
  j.child = child;
  j.xyz = xyz;
  j.axis = axis;
  j.lower = deg(lower_deg);
  j.upper = deg(upper_deg);
  j.velocity = deg(velocity_deg_s);
  j.effort = effort;
  return j;
}

DemoJoint fixed(const std::string& name, const std::string& parent, const std::string& child,
                const Eigen::Vector3d& xyz, const Eigen::Vector3d& rpy) {
  DemoJoint j;
  j.name = name;
  j.type = "fixed";
  j.parent = parent;
  j.child = child;
  j.xyz = xyz;
  j.rpy = rpy;
  return j;
}

}  // namespace

DemoRobot buildHtR6() {
  DemoRobot r;
  r.name = "ht_r6";
  const Detail v = visualDetail(), c = collisionDetail();
  const Eigen::Vector4d graphite(0.22, 0.23, 0.25, 1.0), teal(0.05, 0.45, 0.55, 1.0),
      steel(0.62, 0.64, 0.66, 1.0), copper(0.72, 0.45, 0.20, 1.0);
  auto link = [&](const std::string& name, Mesh (*make)(const Detail&), double mass,
                  const Eigen::Vector4d& rgba) {
    r.links.push_back({name, make(v), make(c), mass, rgba});
  };
  link("base_link", htR6BaseLink, 420.0, graphite);
  link("link_1", htR6Link1, 520.0, teal);
  link("link_2", htR6Link2, 230.0, teal);
  link("link_3", htR6Link3, 190.0, teal);
  link("link_4", htR6Link4, 70.0, teal);
  link("link_5", htR6Link5, 28.0, teal);
  link("link_6", htR6Link6, 4.0, steel);
  r.links.push_back({"tool0", {}, {}, 0.0, {}});
  link("tool", htR6SpotWeldGun, 55.0, copper);

  // Joint angles in the URDF convention (zero: upper arm vertical, forearm forward). Controller
  // (KUKA-style) angles: A2_ctrl = A2 - 90 deg, A3_ctrl = A3 + 90 deg; the ranges below are the
  // controller ranges A2 -140..-5 deg and A3 -120..168 deg moved into this convention.
  using V = Eigen::Vector3d;
  r.joints.push_back(revolute("joint_a1", "base_link", "link_1", V(0, 0, 0.25), V::UnitZ(), -185, 185, 105, 16000));
  r.joints.push_back(revolute("joint_a2", "link_1", "link_2", V(0.35, 0, 0.425), V::UnitY(), -50, 85, 101, 22000));
  r.joints.push_back(revolute("joint_a3", "link_2", "link_3", V(0, 0, 1.15), V::UnitY(), -210, 78, 107, 12000));
  r.joints.push_back(revolute("joint_a4", "link_3", "link_4", V(0.45, 0, 0.04), V::UnitX(), -350, 350, 136, 2200));
  r.joints.push_back(revolute("joint_a5", "link_4", "link_5", V(0.75, 0, 0), V::UnitY(), -122.5, 122.5, 129, 2200));
  r.joints.push_back(revolute("joint_a6", "link_5", "link_6", V(0.19, 0, 0), V::UnitX(), -350, 350, 206, 1100));
  // tool0: ROS-Industrial flange frame, z out of the flange (along link_6 x).
  r.joints.push_back(fixed("link_6-tool0", "link_6", "tool0", V(0.025, 0, 0), V(0, std::numbers::pi / 2, 0)));
  r.joints.push_back(fixed("tool0-tool", "tool0", "tool", V::Zero(), V::Zero()));
  return r;
}

Eigen::Isometry3d toolAtZero(const DemoRobot& robot, const std::string& link) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  std::string current = link;
  // Walk up to the root; joints at zero contribute their origins only.
  std::vector<const DemoJoint*> chain;
  for (bool found = true; found;) {
    found = false;
    for (const DemoJoint& j : robot.joints) {
      if (j.child == current) {
        chain.push_back(&j);
        current = j.parent;
        found = true;
        break;
      }
    }
  }
  for (auto it = chain.rbegin(); it != chain.rend(); ++it) {
    Eigen::Isometry3d J = Eigen::Isometry3d::Identity();
    J.linear() = rpyMatrix((*it)->rpy);
    J.translation() = (*it)->xyz;
    T = T * J;
  }
  return T;
}

std::string urdfText(const DemoRobot& robot) {
  std::string s = "<?xml version=\"1.0\"?>\n";
  s += "<!-- ht_r6: HarnessTwin's demo robot, made by this project (GPL-3.0-or-later, see LICENSE).\n";
  s += "     Generated by tools/make_demo_assets; edit the generator, not this file.\n";
  s += "     Inertials: the collision meshes as uniform solids scaled to the link masses. -->\n";
  s += "<robot name=\"" + robot.name + "\">\n";
  for (const DemoLink& l : robot.links) {
    if (l.collision.empty()) {
      s += "  <link name=\"" + l.name + "\"/>\n";
      continue;
    }
    const MassProperties mp = massPropertiesForMass(l.collision, l.mass);
    const Eigen::Matrix3d& I = mp.inertia;
    s += "  <link name=\"" + l.name + "\">\n";
    s += "    <inertial>\n";
    s += "      <origin xyz=\"" + vec(mp.centre_of_mass, 6) + "\" rpy=\"0 0 0\"/>\n";
    s += "      <mass value=\"" + num(l.mass, 3) + "\"/>\n";
    s += "      <inertia ixx=\"" + num(I(0, 0), 5) + "\" ixy=\"" + num(I(0, 1), 5) + "\" ixz=\"" +
         num(I(0, 2), 5) + "\" iyy=\"" + num(I(1, 1), 5) + "\" iyz=\"" + num(I(1, 2), 5) +
         "\" izz=\"" + num(I(2, 2), 5) + "\"/>\n";
    s += "    </inertial>\n";
    for (const char* kind : {"visual", "collision"}) {
      s += std::string("    <") + kind + ">\n";
      s += "      <origin xyz=\"0 0 0\" rpy=\"0 0 0\"/>\n";
      s += std::string("      <geometry><mesh filename=\"meshes/") + kind + "/" + l.name +
           ".stl\"/></geometry>\n";
      if (std::string(kind) == "visual") {
        s += "      <material name=\"" + l.name + "_color\"><color rgba=\"" +
             num(l.rgba[0], 3) + " " + num(l.rgba[1], 3) + " " + num(l.rgba[2], 3) + " " +
             num(l.rgba[3], 3) + "\"/></material>\n";
      }
      s += std::string("    </") + kind + ">\n";
    }
    s += "  </link>\n";
  }
  for (const DemoJoint& j : robot.joints) {
    s += "  <joint name=\"" + j.name + "\" type=\"" + j.type + "\">\n";
    s += "    <parent link=\"" + j.parent + "\"/>\n";
    s += "    <child link=\"" + j.child + "\"/>\n";
    s += "    <origin xyz=\"" + vec(j.xyz) + "\" rpy=\"" + exact(j.rpy.x()) + " " + exact(j.rpy.y()) +
         " " + exact(j.rpy.z()) + "\"/>\n";
    if (j.type != "fixed") {
      s += "    <axis xyz=\"" + vec(j.axis) + "\"/>\n";
      s += "    <limit lower=\"" + exact(j.lower) + "\" upper=\"" + exact(j.upper) +
           "\" velocity=\"" + exact(j.velocity) + "\" effort=\"" + num(j.effort, 3) + "\"/>\n";
    }
    s += "  </joint>\n";
  }
  s += "</robot>\n";
  return s;
}

}  // namespace twin::demo
