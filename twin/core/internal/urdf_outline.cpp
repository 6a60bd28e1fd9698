#include "twin/core/internal/urdf_outline.h"

#include <tinyxml.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <map>
#include <string_view>

#include "twin/core/error.h"
#include "twin/core/internal/text_input.h"

namespace twin::internal {

std::string elementWhere(long line, const std::string& tag, const std::string& name) {
  return lineRef(line) + ", <" + tag + " name=\"" + name + "\">";
}

namespace {

const char* kBlanks = " \t\r\n";

// Checks one URDF: every failure is an InputError with the file, the line and the path of the
// element below its <link>/<joint> (`line 14, <link name="l1"> <visual> <geometry> <mesh>`).
class Checker {
 public:
  explicit Checker(const std::string& file) : file_(file) {}

  // The owner (<link>/<joint>/<material>/<robot>) that errors below name.
  void setOwner(const TiXmlElement* owner) { owner_ = owner; }

  std::string where(const TiXmlElement* el) const {
    std::string path;
    for (const TiXmlNode* n = el; n && n != owner_; n = n->Parent()) {
      path = " <" + std::string(n->Value()) + ">" + path;
    }
    std::string head = "<" + std::string(owner_->Value());
    if (const char* name = owner_->Attribute("name")) head += " name=\"" + std::string(name) + "\"";
    return lineRef(el->Row()) + ", " + head + ">" + path;
  }

  [[noreturn]] void fail(const TiXmlElement* el, const std::string& field,
                         const std::string& expected, const std::string& found) const {
    throw InputError(file_, where(el), field, expected, found);
  }

  void warn(const TiXmlElement* el, const std::string& what) {
    warnings_.push_back(file_ + ":" + where(el) + ": " + what);
  }

  const char* requiredAttribute(const TiXmlElement* el, const char* attr) const {
    const char* v = el->Attribute(attr);
    if (!v || std::string_view(v).find_first_not_of(kBlanks) == std::string_view::npos) {
      fail(el, attr, std::string("a ") + attr + " attribute", v ? "an empty one" : "none");
    }
    return v;
  }

  // `count` blank-separated finite numbers (count < 0: any number >= 1), or nullopt if the
  // attribute is absent and not required. Rejects decimal commas, inf/nan and overflow by name.
  std::optional<std::vector<double>> numbers(const TiXmlElement* el, const char* attr, int count,
                                             bool required) const {
    const char* text = required ? requiredAttribute(el, attr) : el->Attribute(attr);
    if (!text) return std::nullopt;
    const std::string value(text);
    const std::string expected_count =
        count == 1 ? "a number" : count < 0 ? "numbers" : std::to_string(count) + " numbers";
    std::vector<double> out;
    std::size_t pos = value.find_first_not_of(kBlanks);
    while (pos != std::string::npos) {
      const std::size_t end = std::min(value.find_first_of(kBlanks, pos), value.size());
      const std::string token = value.substr(pos, end - pos);
      if (std::optional<double> d = parseFiniteDouble(token)) {
        out.push_back(*d);
      } else if (token.find(',') != std::string::npos) {
        fail(el, attr, expected_count + " with a decimal point, separated by blanks",
             internal::quoted(value) + " (a decimal comma or comma-separated list)");
      } else {
        std::string lower = token;
        for (char& c : lower) c = char(std::tolower(static_cast<unsigned char>(c)));
        const bool non_finite =
            lower.find("inf") != std::string::npos || lower.find("nan") != std::string::npos;
        fail(el, attr, count == 1 ? std::string("a finite number") : "finite " + expected_count,
             internal::quoted(value) + (non_finite ? " (not finite)" : " (not a decimal number within double range)"));
      }
      pos = value.find_first_not_of(kBlanks, end);
    }
    if (out.empty() || (count >= 0 && int(out.size()) != count)) {
      fail(el, attr, expected_count, internal::quoted(value));
    }
    return out;
  }

  std::optional<double> number(const TiXmlElement* el, const char* attr, bool required) const {
    auto v = numbers(el, attr, 1, required);
    return v ? std::optional<double>((*v)[0]) : std::nullopt;
  }

  double positive(const TiXmlElement* el, const char* attr) const {
    const double v = *number(el, attr, true);
    if (!(v > 0.0)) fail(el, attr, "a positive number", internal::quoted(el->Attribute(attr)));
    return v;
  }

  void origin(const TiXmlElement* parent) const {
    if (const TiXmlElement* o = parent->FirstChildElement("origin")) {
      numbers(o, "xyz", 3, false);
      numbers(o, "rpy", 3, false);
    }
  }

  void color(const TiXmlElement* material) const {
    if (const TiXmlElement* c = material->FirstChildElement("color")) numbers(c, "rgba", 4, true);
  }

  std::vector<std::string> takeWarnings() { return std::move(warnings_); }

 private:
  const std::string& file_;
  const TiXmlElement* owner_ = nullptr;
  std::vector<std::string> warnings_;
};

void checkInertial(Checker& c, const TiXmlElement* inertial) {
  c.origin(inertial);
  const TiXmlElement* mass = inertial->FirstChildElement("mass");
  if (!mass) c.fail(inertial, "<mass>", "a <mass value> element", "none");
  c.number(mass, "value", true);
  const TiXmlElement* inertia = inertial->FirstChildElement("inertia");
  if (!inertia) c.fail(inertial, "<inertia>", "an <inertia ixx ... izz> element", "none");
  for (const char* a : {"ixx", "ixy", "ixz", "iyy", "iyz", "izz"}) c.number(inertia, a, true);
}

UrdfShapeOutline checkShape(Checker& c, const TiXmlElement* el, const std::string& group) {
  UrdfShapeOutline out;
  out.group = group;
  out.line = el->Row();
  c.origin(el);
  const TiXmlElement* geometry = el->FirstChildElement("geometry");
  if (!geometry) c.fail(el, "<geometry>", "a <geometry> element", "none");
  // urdfdom reads the first child element of <geometry> as the shape.
  const TiXmlElement* shape = geometry->FirstChildElement();
  if (!shape) c.fail(geometry, "shape", "one of <mesh>, <box>, <cylinder>, <sphere>", "none");
  out.shape = shape->Value();
  out.shape_line = shape->Row();
  if (out.shape == "mesh") {
    out.filename = c.requiredAttribute(shape, "filename");
    if (auto s = c.numbers(shape, "scale", 3, false)) {
      if ((*s)[0] == 0.0 || (*s)[1] == 0.0 || (*s)[2] == 0.0) {
        c.fail(shape, "scale", "non-zero scale factors", internal::quoted(shape->Attribute("scale")));
      }
    }
  } else if (out.shape == "box") {
    const std::vector<double> size = *c.numbers(shape, "size", 3, true);
    if (!(size[0] > 0.0 && size[1] > 0.0 && size[2] > 0.0)) {
      c.fail(shape, "size", "3 positive numbers", internal::quoted(shape->Attribute("size")));
    }
  } else if (out.shape == "cylinder") {
    c.positive(shape, "radius");
    c.positive(shape, "length");
  } else if (out.shape == "sphere") {
    c.positive(shape, "radius");
  } else {
    c.fail(shape, "shape", "one of <mesh>, <box>, <cylinder>, <sphere>", "<" + out.shape + ">");
  }
  if (group == "visual") {
    if (const TiXmlElement* material = el->FirstChildElement("material")) {
      // Without a name attribute urdfdom drops the whole visual (an empty name is fine).
      if (!material->Attribute("name")) c.fail(material, "name", "a name attribute (may be empty)", "none");
      c.color(material);
    }
  }
  return out;
}

UrdfLinkOutline checkLink(Checker& c, const TiXmlElement* el) {
  UrdfLinkOutline link;
  link.line = el->Row();
  link.name = c.requiredAttribute(el, "name");
  c.setOwner(el);
  if (const TiXmlElement* inertial = el->FirstChildElement("inertial")) checkInertial(c, inertial);
  for (const TiXmlElement* v = el->FirstChildElement("visual"); v; v = v->NextSiblingElement("visual")) {
    link.visuals.push_back(checkShape(c, v, "visual"));
  }
  for (const TiXmlElement* v = el->FirstChildElement("collision"); v;
       v = v->NextSiblingElement("collision")) {
    link.collisions.push_back(checkShape(c, v, "collision"));
  }
  return link;
}

// Joint attributes and children that need no other joint or link to check.
UrdfJointOutline checkJoint(Checker& c, const TiXmlElement* el) {
  UrdfJointOutline joint;
  joint.line = el->Row();
  joint.name = c.requiredAttribute(el, "name");
  c.setOwner(el);
  joint.type = c.requiredAttribute(el, "type");
  const bool known_moving =
      joint.type == "revolute" || joint.type == "continuous" || joint.type == "prismatic";
  if (!known_moving && joint.type != "fixed") {
    const bool urdf_type = joint.type == "floating" || joint.type == "planar";
    c.fail(el, "type", "revolute, continuous, prismatic or fixed",
           internal::quoted(joint.type) + (urdf_type ? " (a URDF type HarnessTwin does not support)" : ""));
  }
  const bool needs_limit = joint.type == "revolute" || joint.type == "prismatic";
  c.origin(el);
  if (const TiXmlElement* axis = el->FirstChildElement("axis")) {
    // urdfdom reads <axis/> without xyz as (0, 0, 0).
    const std::vector<double> xyz = *c.numbers(axis, "xyz", 3, true);
    if (known_moving && std::sqrt(xyz[0] * xyz[0] + xyz[1] * xyz[1] + xyz[2] * xyz[2]) < 1e-12) {
      c.fail(axis, "xyz", "a non-zero axis", internal::quoted(axis->Attribute("xyz")));
    }
  }
  const TiXmlElement* limit = el->FirstChildElement("limit");
  if (!limit && needs_limit) {
    c.fail(el, "<limit>", "a <limit lower upper effort velocity> element (" + joint.type +
                              " joints need one)", "none");
  }
  if (limit) {
    const double effort = *c.number(limit, "effort", true);
    const double velocity = *c.number(limit, "velocity", true);
    if (effort < 0.0) c.fail(limit, "effort", "a number >= 0", internal::quoted(limit->Attribute("effort")));
    if (!(velocity > 0.0)) {
      c.fail(limit, "velocity", "a positive number", internal::quoted(limit->Attribute("velocity")));
    }
    const std::optional<double> lower = c.number(limit, "lower", false);
    const std::optional<double> upper = c.number(limit, "upper", false);
    joint.lower_given = lower.has_value();
    joint.upper_given = upper.has_value();
    if (needs_limit) {
      if (!lower && !upper) {
        c.fail(limit, "lower, upper", "a range lower < upper",
               "neither (both default to 0, which locks the joint; use type=\"fixed\" for that)");
      }
      const double lo = lower.value_or(0.0), hi = upper.value_or(0.0);
      if (!(lo < hi)) {
        c.fail(limit, "lower, upper", "lower < upper",
               "lower=" + formatForMessage(lo) + (lower ? "" : " (default)") + " upper=" +
                   formatForMessage(hi) + (upper ? "" : " (default)") +
                   (lo == hi ? ": a locked joint (use type=\"fixed\")" : ""));
      }
      if (!lower || !upper) {
        c.warn(limit, std::string(lower ? "upper" : "lower") + " is missing and defaults to 0");
      }
    }
  }
  if (const TiXmlElement* s = el->FirstChildElement("safety_controller")) {
    c.number(s, "k_velocity", true);
    for (const char* a : {"k_position", "soft_lower_limit", "soft_upper_limit"}) c.number(s, a, false);
  }
  if (const TiXmlElement* d = el->FirstChildElement("dynamics")) {
    const bool damping = c.number(d, "damping", false).has_value();
    const bool friction = c.number(d, "friction", false).has_value();
    if (!damping && !friction) c.fail(d, "damping, friction", "at least one of them", "neither");
  }
  if (const TiXmlElement* cal = el->FirstChildElement("calibration")) {
    c.number(cal, "rising", false);
    c.number(cal, "falling", false);
  }
  if (const TiXmlElement* m = el->FirstChildElement("mimic")) {
    c.requiredAttribute(m, "joint");
    c.number(m, "multiplier", false);
    c.number(m, "offset", false);
  }
  if (const TiXmlElement* a = el->FirstChildElement("twin:acceleration")) {
    joint.acceleration = c.positive(a, "value");
  }
  if (joint.type == "continuous" && !limit) {
    c.warn(el, "continuous joint without <limit velocity>: velocity and acceleration limits are 0 (unknown)");
  }
  return joint;
}

const TiXmlElement* linkEnd(const TiXmlElement* joint, const char* tag, Checker& c) {
  const TiXmlElement* e = joint->FirstChildElement(tag);
  if (!e) c.fail(joint, std::string("<") + tag + " link>", std::string("a <") + tag + " link=...> element", "none");
  c.requiredAttribute(e, "link");
  return e;
}

// Parent/child references, one parent per link, one root, no cycles; mimic sources.
void checkTree(Checker& c, UrdfOutline& out, const std::vector<const TiXmlElement*>& link_xml,
               const std::vector<const TiXmlElement*>& joint_xml) {
  std::map<std::string, int> link_by_name, joint_by_name;
  for (std::size_t i = 0; i < out.links.size(); ++i) link_by_name[out.links[i].name] = int(i);
  for (std::size_t i = 0; i < out.joints.size(); ++i) joint_by_name[out.joints[i].name] = int(i);

  for (std::size_t ji = 0; ji < out.joints.size(); ++ji) {
    UrdfJointOutline& j = out.joints[ji];
    c.setOwner(joint_xml[ji]);
    for (const char* tag : {"parent", "child"}) {
      const TiXmlElement* e = linkEnd(joint_xml[ji], tag, c);
      const std::string name = e->Attribute("link");
      const auto it = link_by_name.find(name);
      if (it == link_by_name.end()) {
        c.fail(e, "link", "the name of a <link> of this robot", internal::quoted(name) + " (no such link)");
      }
      (std::string_view(tag) == "parent" ? j.parent_link : j.child_link) = it->second;
    }
    if (j.parent_link == j.child_link) {
      c.fail(joint_xml[ji], "<child link>", "a child other than the parent",
             internal::quoted(out.links[j.child_link].name) + " (a cycle of one joint)");
    }
    UrdfLinkOutline& child = out.links[j.child_link];
    if (child.parent_joint >= 0) {
      const UrdfJointOutline& first = out.joints[child.parent_joint];
      c.fail(joint_xml[ji], "<child link>", "a link without another parent joint (a URDF is a tree)",
             internal::quoted(child.name) + " is already the child of <joint name=\"" + first.name +
                 "\"> at " + lineRef(first.line) + " (a closed loop or a duplicated joint)");
    }
    child.parent_joint = int(ji);
    out.links[j.parent_link].child_joints.push_back(int(ji));
  }

  std::vector<int> roots;
  for (std::size_t i = 0; i < out.links.size(); ++i) {
    if (out.links[i].parent_joint < 0) roots.push_back(int(i));
  }
  if (roots.size() > 1) {
    const UrdfLinkOutline& a = out.links[roots[0]];
    const UrdfLinkOutline& b = out.links[roots[1]];
    c.setOwner(link_xml[roots[1]]);
    c.fail(link_xml[roots[1]], "parent", "one root link (every other link the child of a joint)",
           std::to_string(roots.size()) + " roots: <link name=\"" + a.name + "\"> at " +
               lineRef(a.line) + " and <link name=\"" + b.name + "\"> at " + lineRef(b.line));
  }
  if (!roots.empty()) {
    out.root_link = roots[0];
    // Depth-first, children in document order (a stack with children pushed in reverse).
    std::vector<int> stack{out.root_link};
    while (!stack.empty()) {
      const int l = stack.back();
      stack.pop_back();
      out.link_order.push_back(l);
      if (out.links[l].parent_joint >= 0) out.joint_order.push_back(out.links[l].parent_joint);
      const std::vector<int>& kids = out.links[l].child_joints;
      for (auto it = kids.rbegin(); it != kids.rend(); ++it) stack.push_back(out.joints[*it].child_link);
    }
  }
  if (out.link_order.size() != out.links.size()) {
    // Every link has at most one parent, so a link the walk missed leads up into a cycle.
    std::vector<bool> reached(out.links.size(), false);
    for (int l : out.link_order) reached[l] = true;
    int l = int(std::find(reached.begin(), reached.end(), false) - reached.begin());
    std::vector<int> seen_at(out.links.size(), -1);
    std::vector<int> path;
    while (seen_at[l] < 0) {
      seen_at[l] = int(path.size());
      path.push_back(l);
      l = out.joints[out.links[l].parent_joint].parent_link;
    }
    // path runs child -> parent; print the cycle parent -> child.
    std::string cycle = out.links[l].name;
    for (int k = int(path.size()) - 1; k >= seen_at[l]; --k) cycle += " -> " + out.links[path[k]].name;
    const int closing = out.links[l].parent_joint;
    c.setOwner(joint_xml[closing]);
    c.fail(joint_xml[closing], "<child link>", "a tree (no link its own ancestor)",
           "the cycle " + cycle + (roots.empty() ? " (no root link)" : ""));
  }

  for (std::size_t ji = 0; ji < out.joints.size(); ++ji) {
    UrdfJointOutline& j = out.joints[ji];
    const TiXmlElement* m = joint_xml[ji]->FirstChildElement("mimic");
    if (!m || j.type == "fixed") continue;
    c.setOwner(joint_xml[ji]);
    const std::string source = m->Attribute("joint");
    const auto it = joint_by_name.find(source);
    if (it == joint_by_name.end()) {
      c.fail(m, "joint", "the name of a <joint> of this robot", internal::quoted(source) + " (no such joint)");
    }
    if (it->second == int(ji) || out.joints[it->second].type == "fixed") {
      c.fail(m, "joint", "another, moving joint",
             internal::quoted(source) + (it->second == int(ji) ? " (itself)" : " (a fixed joint)"));
    }
    j.mimic_source = it->second;
  }
  for (std::size_t ji = 0; ji < out.joints.size(); ++ji) {
    int steps = 0;
    for (int s = out.joints[ji].mimic_source; s >= 0; s = out.joints[s].mimic_source) {
      if (++steps > int(out.joints.size())) {
        c.setOwner(joint_xml[ji]);
        c.fail(joint_xml[ji]->FirstChildElement("mimic"), "joint", "a mimic chain that ends at an actuated joint",
               "a cycle of mimic joints");
      }
    }
  }
}

}  // namespace

// TinyXML 2.6 reads past the end of the text on invalid or truncated UTF-8 (found by fuzzing under
// ASan), and urdfdom parses with it too: only strict UTF-8 without NUL bytes goes on.
void checkUtf8(const std::string& text, const std::string& file) {
  const auto* b = reinterpret_cast<const unsigned char*>(text.data());
  const std::size_t n = text.size();
  for (std::size_t i = 0; i < n;) {
    const unsigned char c = b[i];
    std::size_t len = 0;
    if (c == 0) {
      len = 0;
    } else if (c < 0x80) {
      len = 1;
    } else if (c >= 0xC2 && c <= 0xDF) {
      len = 2;
    } else if (c >= 0xE0 && c <= 0xEF) {
      len = 3;
    } else if (c >= 0xF0 && c <= 0xF4) {
      len = 4;
    }
    bool ok = len > 0 && i + len <= n;
    for (std::size_t k = 1; ok && k < len; ++k) ok = (b[i + k] & 0xC0) == 0x80;
    if (!ok) {
      char hex[8];
      std::snprintf(hex, sizeof hex, "0x%02X", unsigned(c));
      throw InputError(file, "byte " + std::to_string(i), "encoding", "UTF-8 text",
                       c == 0 ? std::string("a NUL byte") : std::string("the byte ") + hex);
    }
    i += len;
  }
}

UrdfOutline outlineUrdf(const std::string& xml, const std::string& file) {
  checkUtf8(xml, file);
  TiXmlDocument doc;
  doc.Parse(xml.c_str(), nullptr, TIXML_ENCODING_UTF8);
  if (doc.Error()) {
    throw InputError(file, lineRef(doc.ErrorRow()), "XML", "well-formed XML", doc.ErrorDesc());
  }
  const TiXmlElement* robot = doc.RootElement();
  if (!robot || std::string_view(robot->Value()) != "robot") {
    throw InputError(file, robot ? lineRef(robot->Row()) : "", "root element", "<robot>",
                     robot ? std::string("<").append(robot->Value()).append(">") : "no element");
  }
  Checker c(file);
  c.setOwner(robot);
  UrdfOutline out;
  out.robot_line = robot->Row();
  out.robot_name = c.requiredAttribute(robot, "name");

  std::map<std::string, long> seen_materials;
  for (const TiXmlElement* m = robot->FirstChildElement("material"); m;
       m = m->NextSiblingElement("material")) {
    c.setOwner(m);
    const std::string name = c.requiredAttribute(m, "name");
    if (!seen_materials.emplace(name, m->Row()).second) {
      c.fail(m, "name", "a unique material name", internal::quoted(name) + " (also at " + lineRef(seen_materials[name]) + ")");
    }
    c.color(m);
  }

  std::vector<const TiXmlElement*> link_xml, joint_xml;
  std::map<std::string, long> seen;
  for (const TiXmlElement* l = robot->FirstChildElement("link"); l; l = l->NextSiblingElement("link")) {
    c.setOwner(l);
    out.links.push_back(checkLink(c, l));
    if (!seen.emplace(out.links.back().name, l->Row()).second) {
      c.fail(l, "name", "a unique link name", internal::quoted(out.links.back().name) + " (also at " +
                                                   lineRef(seen[out.links.back().name]) + ")");
    }
    link_xml.push_back(l);
  }
  if (out.links.empty()) {
    throw InputError(file, lineRef(robot->Row()) + ", <robot>", "<link>", "at least one link", "none");
  }
  seen.clear();
  for (const TiXmlElement* j = robot->FirstChildElement("joint"); j; j = j->NextSiblingElement("joint")) {
    c.setOwner(j);
    out.joints.push_back(checkJoint(c, j));
    if (!seen.emplace(out.joints.back().name, j->Row()).second) {
      c.fail(j, "name", "a unique joint name", internal::quoted(out.joints.back().name) + " (also at " +
                                                    lineRef(seen[out.joints.back().name]) + ")");
    }
    joint_xml.push_back(j);
  }
  checkTree(c, out, link_xml, joint_xml);
  out.warnings = c.takeWarnings();
  return out;
}

}  // namespace twin::internal
