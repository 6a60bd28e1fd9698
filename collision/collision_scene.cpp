#include "collision/collision_scene.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <stdexcept>

#include <tbb/parallel_for.h>

#include "collision/internal/collision_scene_impl.h"
#include "collision/internal/surface_samples.h"
#include "twin/core/kinematics.h"

namespace twin {
namespace {

std::shared_ptr<Bvh> makeBvh(const Mesh& mesh) {
  auto bvh = std::make_shared<Bvh>();
  std::vector<fcl::Triangle> tris;
  tris.reserve(mesh.triangles.size());
  for (const auto& t : mesh.triangles) tris.emplace_back(std::size_t(t[0]), std::size_t(t[1]), std::size_t(t[2]));
  bvh->beginModel(int(mesh.triangles.size()), int(mesh.vertices.size()));
  bvh->addSubModel(mesh.vertices, tris);
  bvh->endModel();
  return bvh;
}

RigidGeometry makeGeometry(Mesh mesh, const SceneParams& params) {
  RigidGeometry g;
  g.mesh = std::move(mesh);
  g.bvh = makeBvh(g.mesh);
  g.points = MeshPointDistance(g.mesh);
  SurfaceSamples samples = surfaceSamples(g.mesh, params.surface_sample_m);
  g.samples = std::move(samples.points);
  g.sample_gap = samples.gap;
  g.clusters = clusterSamples(g.samples, params.sample_cluster_m);
  const Eigen::AlignedBox3d box = g.mesh.bounds();
  g.centre = box.center();
  for (const auto& v : g.mesh.vertices) g.radius = std::max(g.radius, (v - g.centre).norm());
  return g;
}

}  // namespace

const char* toString(ObjectKind kind) {
  switch (kind) {
    case ObjectKind::kLink: return "link";
    case ObjectKind::kHarness: return "harness";
    case ObjectKind::kClamp: return "clamp";
    case ObjectKind::kRope: return "rope";
    case ObjectKind::kEnvironment: return "environment";
  }
  return "?";
}

CollisionScene::CollisionScene(SceneDescription description, const EnvironmentDistanceField* environment,
                               const SceneParams& params)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.desc = std::move(description);
  m.env = environment;
  m.params = params;
  // Robot links with collision geometry.
  std::vector<std::vector<int>> link_object(m.desc.robots.size());
  for (std::size_t r = 0; r < m.desc.robots.size(); ++r) {
    const SceneRobot& robot = m.desc.robots[r];
    link_object[r].assign(robot.model.links.size(), -1);
    for (std::size_t l = 0; l < robot.model.links.size(); ++l) {
      const Link& link = robot.model.links[l];
      if (link.collision.mesh.empty()) continue;
      SceneObject o;
      o.kind = link.name.rfind("harness_", 0) == 0 ? ObjectKind::kHarness : ObjectKind::kLink;
      o.name = robot.name_prefix + link.name;
      o.robot = int(r);
      o.link = int(l);
      link_object[r][l] = int(m.objects.size());
      m.objects.push_back(o);
      m.geometry.push_back(makeGeometry(link.collision.mesh, m.params));
      m.T_link_object.push_back(Eigen::Isometry3d::Identity());
    }
  }
  for (std::size_t i = 0; i < m.desc.attached.size(); ++i) {
    const AttachedMesh& a = m.desc.attached[i];
    if (a.robot < 0 || std::size_t(a.robot) >= m.desc.robots.size()) throw std::invalid_argument("attached mesh " + a.name + ": no robot " + std::to_string(a.robot));
    const int link = m.desc.robots[std::size_t(a.robot)].model.linkIndex(a.link);
    if (link < 0) throw std::invalid_argument("attached mesh " + a.name + ": no link " + a.link);
    SceneObject o;
    o.kind = a.kind;
    o.name = a.name;
    o.robot = a.robot;
    o.link = link;
    o.attached = int(i);
    m.objects.push_back(o);
    m.geometry.push_back(makeGeometry(a.mesh.transformed(a.T_link_mesh), m.params));
    m.T_link_object.push_back(Eigen::Isometry3d::Identity());
  }
  for (std::size_t i = 0; i < m.desc.ropes.size(); ++i) {
    const RopeSpec& rope = m.desc.ropes[i];
    if (rope.radius_m.size() < 2) throw std::invalid_argument("rope " + rope.name + ": fewer than 2 nodes");
    SceneObject o;
    o.kind = ObjectKind::kRope;
    o.name = rope.name;
    o.rope = int(i);
    m.objects.push_back(o);
    m.geometry.emplace_back();
    m.T_link_object.push_back(Eigen::Isometry3d::Identity());
    std::vector<double> seg;
    for (std::size_t k = 0; k + 1 < rope.radius_m.size(); ++k) seg.push_back(std::max(rope.radius_m[k], rope.radius_m[k + 1]));
    m.rope_radius.push_back(seg);
  }
  for (std::size_t o = 0; o < m.objects.size(); ++o) m.extent.push_back(m.objects[o].rope >= 0 ? 0.0 : m.geometry[o].points.radius());
  m.T_world.assign(m.objects.size(), Eigen::Isometry3d::Identity());

  // The allowed-pairs table.
  auto allow = [&](int a, int b) {
    if (a >= 0 && b >= 0 && a != b) m.allowed.insert(m.key(a, b));
  };
  for (std::size_t r = 0; r < m.desc.robots.size(); ++r) {
    const RobotModel& model = m.desc.robots[r].model;
    for (std::size_t l = 0; l < model.links.size(); ++l) {
      const int obj = link_object[r][l];
      if (obj < 0) continue;
      // Adjacent: the nearest ancestor with geometry (links without geometry, such as tool0, are
      // transparent).
      int joint = model.links[l].parent_joint;
      while (joint >= 0) {
        const int parent = model.joints[std::size_t(joint)].parent_link;
        if (link_object[r][std::size_t(parent)] >= 0) {
          allow(obj, link_object[r][std::size_t(parent)]);
          break;
        }
        joint = model.links[std::size_t(parent)].parent_joint;
      }
    }
  }
  for (std::size_t o = 0; o < m.objects.size(); ++o) {
    const SceneObject& obj = m.objects[o];
    if (obj.attached < 0) continue;
    allow(int(o), link_object[std::size_t(obj.robot)][std::size_t(obj.link)]);
    for (const auto& name : m.desc.attached[std::size_t(obj.attached)].allowed_with) allow(int(o), findObject(name));
  }
  for (const auto& [a, b] : m.desc.allowed) allow(findObject(a), findObject(b));
  m.rope_first.resize(m.desc.ropes.size());
  m.rope_last.resize(m.desc.ropes.size());
  for (std::size_t o = 0; o < m.objects.size(); ++o) {
    const int rope = m.objects[o].rope;
    if (rope < 0) continue;
    for (const auto& name : m.desc.ropes[std::size_t(rope)].first_allowed) m.rope_first[std::size_t(rope)].insert(findObject(name));
    for (const auto& name : m.desc.ropes[std::size_t(rope)].last_allowed) m.rope_last[std::size_t(rope)].insert(findObject(name));
  }
  const int n = int(m.objects.size());
  for (int a = 0; a < n; ++a) {
    for (int b = a + 1; b < n; ++b) {
      bool left_out = m.isAllowed(a, b);
      // A rope whose every segment is an allowed end segment against the other object.
      for (const auto& [rope_obj, other] : {std::make_pair(a, b), std::make_pair(b, a)}) {
        const int rope = m.objects[std::size_t(rope_obj)].rope;
        if (rope >= 0 && m.objects[std::size_t(other)].rope < 0) {
          const auto [lo, hi] = m.segmentRange(rope, other);
          if (lo >= hi) left_out = true;
        }
      }
      (left_out ? m.allowed_pairs : m.pairs).push_back({a, b});
    }
  }
  if (m.env && !m.env->empty()) {
    std::set<int> fixed;
    for (const auto& name : m.desc.environment_allowed) fixed.insert(findObject(name));
    for (int a = 0; a < n; ++a) (fixed.count(a) ? m.allowed_pairs : m.pairs).push_back({a, kEnvironmentObject});
  }
  SceneState initial;
  for (const auto& r : m.desc.robots) initial.q.push_back(Eigen::VectorXd::Zero(r.model.dof()));
  for (const auto& rope : m.desc.ropes) initial.rope_nodes.emplace_back(rope.radius_m.size(), Eigen::Vector3d::Zero());
  setState(initial);
}

CollisionScene::~CollisionScene() = default;
CollisionScene::CollisionScene(CollisionScene&&) noexcept = default;
CollisionScene::CollisionScene(const CollisionScene& other) : impl_(std::make_unique<Impl>(*other.impl_)) {}
CollisionScene& CollisionScene::operator=(CollisionScene&&) noexcept = default;

const SceneDescription& CollisionScene::description() const { return impl_->desc; }
const std::vector<SceneObject>& CollisionScene::objects() const { return impl_->objects; }
const std::vector<ObjectPair>& CollisionScene::pairs() const { return impl_->pairs; }
const std::vector<ObjectPair>& CollisionScene::allowedPairs() const { return impl_->allowed_pairs; }
bool CollisionScene::allowed(int a, int b) const { return impl_->isAllowed(a, b); }
const EnvironmentDistanceField* CollisionScene::environment() const { return impl_->env; }
const SceneState& CollisionScene::state() const { return impl_->state; }

ObjectRef CollisionScene::ref(int object) const {
  if (object == kEnvironmentObject) return {ObjectKind::kEnvironment, "environment"};
  const SceneObject& o = impl_->objects.at(std::size_t(object));
  return {o.kind, o.name};
}

int CollisionScene::findObject(const std::string& name) const {
  for (std::size_t i = 0; i < impl_->objects.size(); ++i) {
    if (impl_->objects[i].name == name) return int(i);
  }
  return -1;
}

void CollisionScene::prepareEnvironmentQueries() const {
  const Impl& m = *impl_;
  if (!m.env || m.env->empty()) return;
  std::vector<int> rigid;
  for (const ObjectPair& p : m.pairs) {
    if (p.b == kEnvironmentObject && m.objects[std::size_t(p.a)].rope < 0) rigid.push_back(p.a);
  }
  tbb::parallel_for(std::size_t(0), rigid.size(), [&](std::size_t k) { m.geometry[std::size_t(rigid[k])].interiorGrid(); });
}

void CollisionScene::setState(const SceneState& state) {
  Impl& m = *impl_;
  if (state.q.size() != m.desc.robots.size()) throw std::invalid_argument("scene state: wrong number of robots");
  if (state.rope_nodes.size() != m.desc.ropes.size()) throw std::invalid_argument("scene state: wrong number of ropes");
  for (std::size_t i = 0; i < m.desc.ropes.size(); ++i) {
    if (state.rope_nodes[i].size() != m.desc.ropes[i].radius_m.size()) {
      throw std::invalid_argument("scene state: rope " + m.desc.ropes[i].name + " has " +
                                  std::to_string(state.rope_nodes[i].size()) + " nodes, expected " +
                                  std::to_string(m.desc.ropes[i].radius_m.size()));
    }
  }
  std::vector<std::vector<Eigen::Isometry3d>> fk(m.desc.robots.size());
  for (std::size_t r = 0; r < m.desc.robots.size(); ++r) {
    const SceneRobot& robot = m.desc.robots[r];
    if (state.q[r].size() != robot.model.dof()) throw std::invalid_argument("scene state: robot " + robot.name + " joint count");
    fk[r] = forwardKinematics(robot.model, robot.T_world_base, state.q[r]);
  }
  for (std::size_t o = 0; o < m.objects.size(); ++o) {
    const SceneObject& obj = m.objects[o];
    if (obj.robot >= 0) m.T_world[o] = fk[std::size_t(obj.robot)][std::size_t(obj.link)] * m.T_link_object[o];
  }
  m.state = state;
}

double CollisionScene::pointSpeedBound(int object, const std::vector<Eigen::VectorXd>& joint_speed,
                                       double rope_node_speed, int relative_to_link, const SpanStart* start) const {
  const Impl& m = *impl_;
  const SceneObject& obj = m.objects.at(std::size_t(object));
  if (obj.rope >= 0) return rope_node_speed;
  const RobotModel& model = m.desc.robots[std::size_t(obj.robot)].model;
  const Eigen::VectorXd& speed = joint_speed.at(std::size_t(obj.robot));
  const std::vector<Eigen::Isometry3d>* T_world_link = nullptr;
  if (start && std::size_t(obj.robot) < start->T_world_link.size() &&
      start->T_world_link[std::size_t(obj.robot)].size() == model.links.size()) {
    T_world_link = &start->T_world_link[std::size_t(obj.robot)];
  }
  const RigidGeometry& g = m.geometry[std::size_t(object)];
  const Eigen::Vector3d centre = T_world_link ? Eigen::Vector3d((*T_world_link)[std::size_t(obj.link)] * g.centre)
                                              : Eigen::Vector3d::Zero();
  const Eigen::VectorXd* velocity = nullptr;
  if (T_world_link && std::size_t(obj.robot) < start->joint_velocity.size() &&
      start->joint_velocity[std::size_t(obj.robot)].size() == model.dof()) {
    velocity = &start->joint_velocity[std::size_t(obj.robot)];
  }
  // Along the velocity: the sphere centre's velocity and the angular velocity at the start.
  Eigen::Vector3d v_centre = Eigen::Vector3d::Zero(), omega = Eigen::Vector3d::Zero();
  double v_l1 = 0.0;
  double reach = m.extent[std::size_t(object)];  // from the current joint's origin, any configuration
  double total = 0.0;
  int link = obj.link;
  while (link != relative_to_link) {
    const int joint = model.links[std::size_t(link)].parent_joint;
    if (joint < 0) break;
    const Joint& j = model.joints[std::size_t(joint)];
    if (j.moves()) {
      // This joint's entry of a joint-space vector (a mimic joint follows its master).
      auto of = [&](const Eigen::VectorXd& per_joint) {
        return j.actuated() ? per_joint[j.q_index]
                            : j.mimic->multiplier * per_joint[model.joints[std::size_t(j.mimic->joint)].q_index];
      };
      const double s = std::abs(of(speed));
      const bool prismatic = j.type == JointType::kPrismatic;
      double r = reach;
      if (T_world_link) {
        // The joint frame is its child link's frame.
        const Eigen::Isometry3d& T_joint = (*T_world_link)[std::size_t(link)];
        const Eigen::Vector3d axis = T_joint.linear() * j.axis;
        const Eigen::Vector3d d = centre - T_joint.translation();
        if (velocity) {
          const double vj = of(*velocity);
          if (prismatic) {
            v_centre += vj * axis;
          } else {
            omega += vj * axis;
            v_centre += vj * axis.cross(d);
          }
          v_l1 += std::abs(vj);
        }
        // The joints below j (all of `total` so far) move the object at most total * duration
        // relative to it within the span.
        if (!prismatic) r = std::min(reach, (d - d.dot(axis) * axis).norm() + g.radius + total * start->duration_s);
      }
      total += prismatic ? s : s * r;
    }
    reach += j.T_parent_joint.translation().norm();
    if (j.type == JointType::kPrismatic) reach += std::max(std::abs(j.limits.lower), std::abs(j.limits.upper));
    link = j.parent_link;
  }
  if (velocity) {
    const double along = v_centre.norm() + omega.norm() * g.radius + 3.0 * v_l1 * (v_l1 * start->duration_s) * (reach + 1.0);
    total = std::min(total, along);
  }
  return total;
}

int CollisionScene::commonLink(int a, int b) const {
  const Impl& m = *impl_;
  if (a < 0 || b < 0) return -1;
  const SceneObject& oa = m.objects.at(std::size_t(a));
  const SceneObject& ob = m.objects.at(std::size_t(b));
  if (oa.rope >= 0 || ob.rope >= 0 || oa.robot < 0 || oa.robot != ob.robot) return -1;
  const RobotModel& model = m.desc.robots[std::size_t(oa.robot)].model;
  auto parentLink = [&](int link) {
    const int joint = model.links[std::size_t(link)].parent_joint;
    return joint < 0 ? -1 : model.joints[std::size_t(joint)].parent_link;
  };
  std::vector<int> above_a;
  for (int l = oa.link; l >= 0; l = parentLink(l)) above_a.push_back(l);
  for (int l = ob.link; l >= 0; l = parentLink(l)) {
    if (std::find(above_a.begin(), above_a.end(), l) != above_a.end()) return l;
  }
  return -1;
}

Mesh CollisionScene::posedMesh(int object) const {
  const Impl& m = *impl_;
  if (m.objects.at(std::size_t(object)).rope >= 0) return {};
  return m.geometry[std::size_t(object)].mesh.transformed(m.T_world[std::size_t(object)]);
}

const std::vector<Eigen::Vector3d>& CollisionScene::ropeNodes(int rope) const {
  return impl_->state.rope_nodes.at(std::size_t(rope));
}

PairClearance CollisionScene::clearance(int pair, DistanceMethod method, double exact_below, bool estimate) const {
  const Impl& m = *impl_;
  const ObjectPair& p = m.pairs.at(std::size_t(pair));
  if (p.b == kEnvironmentObject) return m.againstEnvironment(p.a, method, exact_below);
  const bool rope_a = m.objects[std::size_t(p.a)].rope >= 0, rope_b = m.objects[std::size_t(p.b)].rope >= 0;
  if (rope_a && rope_b) return m.ropeRope(p.a, p.b);
  // A rope's capsules against a mesh are cheap enough to measure exactly for an estimate.
  const double rope_exact_below = estimate ? std::numeric_limits<double>::infinity() : exact_below;
  if (rope_a) return m.ropeMesh(p.a, p.b, rope_exact_below);
  if (rope_b) {
    PairClearance c = m.ropeMesh(p.b, p.a, rope_exact_below);
    std::swap(c.witness_a, c.witness_b);
    return c;
  }
  return m.meshMesh(p.a, p.b, exact_below, estimate);
}

}  // namespace twin
