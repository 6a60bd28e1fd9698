#include "sim/rope_simulation.h"

#include <BulletCollision/CollisionShapes/btConvexHullShape.h>
#include <BulletCollision/NarrowPhaseCollision/btGjkEpa2.h>
#include <BulletSoftBody/btSoftBody.h>
#include <BulletSoftBody/btSoftBodyRigidBodyCollisionConfiguration.h>
#include <BulletSoftBody/btSoftRigidDynamicsWorld.h>
#include <btBulletDynamicsCommon.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "sim/internal/number_text.h"
#include "sim/internal/rope_bending.h"
#include "sim/internal/rope_contact_filter.h"
#include "sim/internal/rope_setup.h"
#include "twin/core/error.h"

namespace twin::sim {
namespace {

using internal::numberText;
using Vec3 = Eigen::Vector3d;

btVector3 toBt(const Vec3& v) { return btVector3(v.x(), v.y(), v.z()); }
Vec3 fromBt(const btVector3& v) { return Vec3(v.x(), v.y(), v.z()); }

btTransform toBt(const Eigen::Isometry3d& T) {
  const Eigen::Matrix3d& R = T.linear();
  btMatrix3x3 basis(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0), R(2, 1), R(2, 2));
  return btTransform(basis, toBt(T.translation()));
}

// Pose at fraction f between two poses: translation linear, rotation by slerp.
Eigen::Isometry3d interpolate(const Eigen::Isometry3d& A, const Eigen::Isometry3d& B, double f) {
  if (f <= 0.0) return A;
  if (f >= 1.0) return B;
  const Eigen::Quaterniond qa(A.linear()), qb(B.linear());
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = qa.slerp(f, qb).normalized().toRotationMatrix();
  T.translation() = (1.0 - f) * A.translation() + f * B.translation();
  return T;
}

// Collision groups: ropes meet colliders only (no collider-collider pairs, no rope-rope contact).
constexpr int kRopeGroup = btBroadphaseProxy::DefaultFilter;
constexpr int kColliderGroup = btBroadphaseProxy::StaticFilter;

struct PieceBody {
  std::unique_ptr<internal::HullPlanes> planes;  // the contact filter's bound (shape's user pointer)
  std::unique_ptr<btConvexHullShape> shape;
  std::unique_ptr<btDefaultMotionState> motion;
  std::unique_ptr<btRigidBody> body;
};

struct ColliderData {
  std::vector<PieceBody> pieces;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();    // now
  Eigen::Isometry3d target = Eigen::Isometry3d::Identity();  // at the end of the next step
  bool kinematic = false;
  std::string name;
};

struct Pin {
  int node = 0;
  int collider = -1;
  Vec3 local = Vec3::Zero();  // in the collider's body frame, or the world for collider -1
};

struct RopeData {
  RopeParams params;
  std::string label;
  std::unique_ptr<btSoftBody> body;
  double rest = 0.0;
  std::vector<Pin> pins;
  int first_free = 0, last_free = 0;
  std::vector<double> mass;  // per node, kg
  double bending_k = 0.0;    // EI / l^3
  // Factorised for one step length; rebuilt when step() uses another.
  std::unique_ptr<internal::RopeBending> bending;
  double bending_h = 0.0;
};

}  // namespace

struct RopeWorld::Impl {
  RopeWorldParams params;
  std::unique_ptr<btSoftBodyRigidBodyCollisionConfiguration> config;
  std::unique_ptr<btCollisionDispatcher> dispatcher;
  std::unique_ptr<btDbvtBroadphase> broadphase;
  std::unique_ptr<btSequentialImpulseConstraintSolver> solver;
  std::unique_ptr<btSoftRigidDynamicsWorld> world;
  std::vector<ColliderData> colliders;
  std::vector<RopeData> ropes;
  double time = 0.0;
  double damping_override = -1.0;  // settle(): damping for every rope; < 0 = each rope's own

  explicit Impl(const RopeWorldParams& p) : params(p) {
    config = std::make_unique<btSoftBodyRigidBodyCollisionConfiguration>();
    dispatcher = std::make_unique<btCollisionDispatcher>(config.get());
    if (p.contact_filter) internal::useRopeContactFilter(*dispatcher);
    broadphase = std::make_unique<btDbvtBroadphase>();
    solver = std::make_unique<btSequentialImpulseConstraintSolver>();
    world = std::make_unique<btSoftRigidDynamicsWorld>(dispatcher.get(), broadphase.get(), solver.get(),
                                                       config.get());
    world->setGravity(toBt(p.gravity));
    btSoftBodyWorldInfo& info = world->getWorldInfo();
    info.m_gravity = toBt(p.gravity);  // soft bodies ignore setGravity (LIBRARY_NOTES)
    info.air_density = 0;              // no aerodynamics: drag is the rope's damping
    // The world constructor's Initialize() set the voxel to 0.25 m; set ours, then Reset().
    // Initialize() also sizes the cell hash: Bullet's 2383 buckets give chains of ten and more
    // once a rope has swept tens of thousands of cells along a program.
    info.m_sparsesdf.Initialize(kSdfHashBuckets, 4 * kSdfCellBudget);
    info.m_sparsesdf.setDefaultVoxelsz(p.sdf_voxel_m);
    info.m_sparsesdf.Reset();
  }

  ~Impl() {
    for (RopeData& r : ropes) world->removeSoftBody(r.body.get());
    for (ColliderData& c : colliders)
      for (PieceBody& pb : c.pieces) world->removeRigidBody(pb.body.get());
    ropes.clear();
    colliders.clear();
    world.reset();
  }

  // Bullet's sparse SDF caches 4x4x4 GJK distances per cell in each convex piece's own frame, so a
  // cell stays valid while the piece moves. Its GarbageCollect() (lifetime 256 steps), called every
  // step, dropped the cells a rope had left a quarter second ago and rebuilt them with 64 GJK
  // queries each when it came back (a third of the run time). Cells are pure functions of the
  // shape and the cell index, so keeping them longer changes no result: age them every step and
  // collect only when the cache grows past kSdfCellBudget cells (about 600 bytes each).
  static constexpr int kSdfCellBudget = 60000;
  static constexpr int kSdfCellLifetime = 4000;  // steps
  static constexpr int kSdfHashBuckets = 40009;   // prime
  static constexpr int kSdfCollectEvery = 500;    // steps between collections over budget
  void collectSdfGarbage() {
    btSparseSdf<3>& sdf = world->getWorldInfo().m_sparsesdf;
    if (sdf.ncells > kSdfCellBudget && sdf.puid - last_sdf_collect >= kSdfCollectEvery) {
      sdf.GarbageCollect(kSdfCellLifetime);  // also advances puid
      last_sdf_collect = sdf.puid;
    } else {
      ++sdf.puid;  // what GarbageCollect does besides collecting
    }
  }
  int last_sdf_collect = 0;

  double dampingOf(const RopeData& r) const {
    return damping_override >= 0.0 ? damping_override : r.params.damping_per_s;
  }

  Vec3 pinTarget(const Pin& pin, const std::vector<Eigen::Isometry3d>& poses) const {
    return pin.collider < 0 ? pin.local : Vec3(poses[pin.collider] * pin.local);
  }

  // One internal step of length h; colliders go from poses0 to poses1.
  void substep(double h, const std::vector<Eigen::Isometry3d>& poses0,
               const std::vector<Eigen::Isometry3d>& poses1) {
    for (std::size_t c = 0; c < colliders.size(); ++c) {
      if (!colliders[c].kinematic) continue;
      const btTransform T = toBt(poses1[c]);
      for (PieceBody& pb : colliders[c].pieces) pb.motion->setWorldTransform(T);
    }
    // The soft-body solver integrates with a float-rounded step (btSoftRigidDynamicsWorld passes
    // float(timeStep)); pinned nodes use the same so that they land exactly on their targets.
    const double sdt = static_cast<double>(static_cast<float>(h));
    for (RopeData& r : ropes) {
      btSoftBody& sb = *r.body;
      sb.m_cfg.kDP = 1.0 - std::exp(-dampingOf(r) * h);
      for (const Pin& pin : r.pins) {
        const Vec3 p0 = pinTarget(pin, poses0), p1 = pinTarget(pin, poses1);
        btSoftBody::Node& n = sb.m_nodes[pin.node];
        n.m_x = toBt(p0);
        n.m_v = toBt((p1 - p0) / sdt);
      }
      if (r.bending_k > 0.0) {
        if (!r.bending || r.bending_h != h) {
          r.bending = std::make_unique<internal::RopeBending>(sb.m_nodes.size(), r.first_free, r.last_free,
                                                              r.mass, r.bending_k, h);
          r.bending_h = h;
        }
        const int n = sb.m_nodes.size();
        std::vector<Vec3> x(n), v(n);
        for (int i = 0; i < n; ++i) {
          x[i] = fromBt(sb.m_nodes[i].m_x);
          v[i] = fromBt(sb.m_nodes[i].m_v);
        }
        r.bending->apply(x, v);
        for (int i = 0; i < n; ++i)
          if (sb.m_nodes[i].m_im > 0) sb.m_nodes[i].m_v = toBt(v[i]);
      }
    }
    world->stepSimulation(h, 0);  // maxSubSteps 0: exactly one step of h
    collectSdfGarbage();
    time += h;
  }

  void step(double dt) {
    const int n = std::max(1, static_cast<int>(std::ceil(dt / params.time_step_s - 1e-9)));
    const double h = dt / n;
    std::vector<Eigen::Isometry3d> start(colliders.size()), p0(colliders.size()), p1(colliders.size());
    for (std::size_t c = 0; c < colliders.size(); ++c) start[c] = colliders[c].pose;
    for (int s = 0; s < n; ++s) {
      for (std::size_t c = 0; c < colliders.size(); ++c) {
        p0[c] = interpolate(start[c], colliders[c].target, static_cast<double>(s) / n);
        p1[c] = interpolate(start[c], colliders[c].target, static_cast<double>(s + 1) / n);
      }
      substep(h, p0, p1);
    }
    for (ColliderData& c : colliders) c.pose = c.target;
  }

  std::vector<Vec3> nodes(int rope) const {
    const btSoftBody& sb = *ropes[rope].body;
    std::vector<Vec3> out(sb.m_nodes.size());
    for (int i = 0; i < sb.m_nodes.size(); ++i) out[i] = fromBt(sb.m_nodes[i].m_x);
    return out;
  }

  RopeStatus status(int rope) const {
    const RopeData& r = ropes[rope];
    const std::vector<Vec3> x = nodes(rope);
    RopeStatus s;
    s.nodes = static_cast<int>(x.size());
    s.rest_length_m = r.rest * (s.nodes - 1);
    for (const Vec3& p : x) s.finite = s.finite && p.allFinite();
    for (int i = 0; i + 1 < s.nodes; ++i) {
      const double len = (x[i + 1] - x[i]).norm();
      s.length_m += len;
      s.max_link_strain = std::max(s.max_link_strain, std::abs(len / r.rest - 1.0));
    }
    s.stretch = s.length_m / s.rest_length_m - 1.0;
    std::vector<Eigen::Isometry3d> poses;
    for (const ColliderData& c : colliders) poses.push_back(c.pose);
    for (const Pin& pin : r.pins) s.max_end_error_m = std::max(s.max_end_error_m, (x[pin.node] - pinTarget(pin, poses)).norm());
    // Clearance of the rope surface: GJK signed distance from each node to each convex piece. The
    // distance is to the piece grown by its margin; the margin is added back so that the clearance
    // is to the hull itself.
    const double radius = r.params.radius_m - params.collider_margin_m;
    for (int c = 0; c < static_cast<int>(colliders.size()); ++c) {
      for (const PieceBody& pb : colliders[c].pieces) {
        btVector3 lo, hi;
        pb.body->getAabb(lo, hi);
        for (int i = 0; i < s.nodes; ++i) {
          const Vec3 q = x[i].cwiseMax(fromBt(lo)).cwiseMin(fromBt(hi));
          if ((q - x[i]).norm() - radius >= s.min_clearance_m) continue;  // cannot beat the best
          btGjkEpaSolver2::sResults res;
          const double d = btGjkEpaSolver2::SignedDistance(toBt(x[i]), 0.0, pb.shape.get(),
                                                           pb.body->getWorldTransform(), res);
          if (d - radius < s.min_clearance_m) {
            s.min_clearance_m = d - radius;
            s.clearance_node = i;
            s.clearance_collider = c;
          }
        }
      }
    }
    return s;
  }
};

RopeWorld::RopeWorld(const RopeWorldParams& params) {
  auto bad = [](const std::string& field, const std::string& expected, const std::string& found) {
    return InputError("", "rope world parameters", field, expected, found);
  };
  if (!params.gravity.allFinite() || params.gravity.norm() == 0.0) {
    throw bad("gravity", "a finite non-zero vector", internal::pointText(params.gravity));
  }
  if (!(params.time_step_s > 0.0 && params.time_step_s <= 0.02)) {
    throw bad("time_step_s", "0 < step <= 0.02 s", numberText(params.time_step_s));
  }
  if (params.solver_iterations < 1 || params.solver_iterations > 10000) {
    throw bad("solver_iterations", "1..10000", std::to_string(params.solver_iterations));
  }
  if (!(params.sdf_voxel_m >= 1e-4 && params.sdf_voxel_m <= 0.25)) {
    throw bad("sdf_voxel_m", "0.0001..0.25 m", numberText(params.sdf_voxel_m));
  }
  if (!(params.collider_margin_m > 0.0 && params.collider_margin_m <= 0.05)) {
    throw bad("collider_margin_m", "0 < margin <= 0.05 m", numberText(params.collider_margin_m));
  }
  impl_ = std::make_unique<Impl>(params);
}

RopeWorld::~RopeWorld() = default;
RopeWorld::RopeWorld(RopeWorld&&) noexcept = default;
RopeWorld& RopeWorld::operator=(RopeWorld&&) noexcept = default;

namespace {

void validateMesh(const Mesh& mesh, const std::string& label) {
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    if (!mesh.vertices[i].allFinite()) {
      throw InputError("", label + ", vertex " + std::to_string(i), "position", "finite coordinates",
                       internal::pointText(mesh.vertices[i]));
    }
  }
  const int nv = static_cast<int>(mesh.vertices.size());
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const Eigen::Vector3i& tri = mesh.triangles[t];
    if (tri.minCoeff() < 0 || tri.maxCoeff() >= nv) {
      throw InputError("", label + ", triangle " + std::to_string(t), "vertex indices",
                       "0.." + std::to_string(nv - 1),
                       std::to_string(tri.minCoeff()) + ".." + std::to_string(tri.maxCoeff()));
    }
  }
}

}  // namespace

int RopeWorld::addCollider(const Collider& collider) { return addCollider(collider, {}); }

int RopeWorld::addCollider(const Collider& collider, const std::vector<Mesh>& convex_pieces) {
  const int index = static_cast<int>(impl_->colliders.size());
  const std::string label = collider.name.empty() ? "collider " + std::to_string(index) : "collider '" + collider.name + "'";
  if (collider.mesh.empty() && convex_pieces.empty()) {
    throw InputError("", label, "mesh", "a closed triangle mesh", "no triangles");
  }
  std::vector<Mesh> pieces = convex_pieces;
  if (pieces.empty()) {
    validateMesh(collider.mesh, label);
    for (ConvexPiece& piece : convexPieces(collider.mesh, impl_->params.pieces).pieces) pieces.push_back(std::move(piece.hull));
  } else {
    for (std::size_t i = 0; i < pieces.size(); ++i) {
      validateMesh(pieces[i], label + ", convex piece " + std::to_string(i));
      if (pieces[i].vertices.empty()) throw InputError("", label + ", convex piece " + std::to_string(i), "vertices", "at least one", "none");
    }
  }
  if (!collider.T_world_body.matrix().allFinite()) {
    throw InputError("", label, "T_world_body", "a finite pose", "non-finite entries");
  }
  ColliderData data;
  data.pose = data.target = collider.T_world_body;
  data.kinematic = collider.kinematic;
  data.name = collider.name;
  const btTransform T = toBt(collider.T_world_body);
  for (const Mesh& piece : pieces) {
    PieceBody pb;
    pb.shape = std::make_unique<btConvexHullShape>();
    for (const Vec3& v : piece.vertices) pb.shape->addPoint(toBt(v), false);
    pb.shape->recalcLocalAabb();
    pb.shape->setMargin(impl_->params.collider_margin_m);
    pb.planes = std::make_unique<internal::HullPlanes>(internal::hullPlanes(piece));
    internal::attachHullPlanes(*pb.shape, *pb.planes);
    pb.motion = std::make_unique<btDefaultMotionState>(T);
    btRigidBody::btRigidBodyConstructionInfo info(0.0, pb.motion.get(), pb.shape.get());
    info.m_friction = 1.0;  // soft contact friction = rope kDF * this
    pb.body = std::make_unique<btRigidBody>(info);
    if (collider.kinematic) {
      pb.body->setCollisionFlags(pb.body->getCollisionFlags() | btCollisionObject::CF_KINEMATIC_OBJECT);
      pb.body->setActivationState(DISABLE_DEACTIVATION);
    }
    impl_->world->addRigidBody(pb.body.get(), kColliderGroup, kRopeGroup);
    data.pieces.push_back(std::move(pb));
  }
  impl_->colliders.push_back(std::move(data));
  return index;
}

int RopeWorld::addRope(const RopeParams& params, const RopeEnd& a, const RopeEnd& b,
                       const std::vector<Eigen::Vector3d>& initial_centerline) {
  Impl& im = *impl_;
  const int index = static_cast<int>(im.ropes.size());
  const std::string label = params.name.empty() ? "rope " + std::to_string(index) : "rope '" + params.name + "'";
  internal::validateRope(params, a, b, static_cast<int>(im.colliders.size()), label);
  const internal::RopeLayout layout = internal::layoutRope(params, a, b, initial_centerline, im.params.gravity, label);

  RopeData r;
  r.params = params;
  r.label = label;
  r.rest = layout.rest_length_m;
  const int n = layout.links + 1;
  auto pinOf = [&](int node, const RopeEnd& end) {
    Pin pin;
    pin.node = node;
    pin.collider = end.collider;
    pin.local = end.collider < 0 ? layout.nodes[node]
                                 : Vec3(im.colliders[end.collider].pose.inverse() * layout.nodes[node]);
    return pin;
  };
  r.pins.push_back(pinOf(0, a));
  if (layout.clamped_a) r.pins.push_back(pinOf(1, a));
  if (layout.clamped_b) r.pins.push_back(pinOf(n - 2, b));
  r.pins.push_back(pinOf(n - 1, b));

  r.body = std::make_unique<btSoftBody>(&im.world->getWorldInfo());
  btSoftBody& sb = *r.body;
  btSoftBody::Material* material = sb.appendMaterial();
  material->m_kLST = 1;  // fully inextensible links (stiffness of the position projection)
  material->m_kAST = 1;
  material->m_kVST = 1;
  // Contact at the rope surface: soft margin + the pieces' margin = radius (margin set before the
  // nodes so that their tree volumes use it).
  sb.getCollisionShape()->setMargin(std::max(params.radius_m - im.params.collider_margin_m, 0.5 * params.radius_m));
  std::vector<double> mass(n, params.mass_per_m * r.rest);
  mass.front() = mass.back() = 0.5 * params.mass_per_m * r.rest;
  for (int i = 0; i < n; ++i) {
    const bool pinned = i < layout.first_free || i > layout.last_free;
    sb.appendNode(toBt(layout.nodes[i]), pinned ? 0.0 : mass[i]);
  }
  // Link order = Bullet's Gauss-Seidel order in PSolve_Links. Two sweeps from the clamps inwards,
  // interleaved (0, n-2, 1, n-3, ...): each pass carries the pinned ends' corrections along the
  // rope from both sides, and consecutive links share no node, so the two sweeps do not wait on
  // each other (the one-way sweep 0..n-2 is a single chain of dependent divisions). Measured on
  // rope_program_bench: 40 iterations, max strain 0.57 % / -0.87 % against 0.63 % / -0.91 % for
  // the one-way sweep, and half the time in PSolve_Links (perf samples 1483 against 2961).
  for (int i = 0, j = n - 2; i <= j; ++i, --j) {
    sb.appendLink(i, i + 1);
    if (j != i) sb.appendLink(j, j + 1);
  }
  btSoftBody::Config& cfg = sb.m_cfg;
  cfg.piterations = im.params.solver_iterations;
  cfg.viterations = 0;
  cfg.diterations = 0;
  cfg.kDP = 0.0;
  cfg.kDF = params.friction;
  cfg.kKHR = 1.0;  // hard contact with static and kinematic colliders (default 0.1 is soft)
  cfg.kCHR = 1.0;
  cfg.collisions = btSoftBody::fCollision::SDF_RS;  // alone: flags are matched with a switch
  sb.setActivationState(DISABLE_DEACTIVATION);
  // Rest lengths: updateConstants() sets them from the geometry (LIBRARY_NOTES); the initial curve is
  // a resampled polyline whose chords are a little shorter than its arcs, so they are set to the
  // real L / links afterwards, and the pending update is cleared so predictMotion does not redo it.
  sb.updateConstants();
  sb.m_bUpdateRtCst = false;
  for (int i = 0; i < sb.m_links.size(); ++i) {
    sb.m_links[i].m_rl = r.rest;
    sb.m_links[i].m_c1 = r.rest * r.rest;
  }
  // Nodes near the ends may ignore contact (m_battach skips them in Bullet's SDF collider).
  if (params.contact_free_end_m > 0.0) {
    for (int i = 0; i < n; ++i) {
      const double s = std::min(i, n - 1 - i) * r.rest;
      if (s <= params.contact_free_end_m) sb.m_nodes[i].m_battach = 1;
    }
  }
  r.first_free = layout.first_free;
  r.last_free = layout.last_free;
  r.mass = mass;
  r.bending_k = params.bending_stiffness_Nm2 / std::pow(r.rest, 3);
  im.world->addSoftBody(r.body.get(), kRopeGroup, kColliderGroup);
  im.ropes.push_back(std::move(r));
  return index;
}

void RopeWorld::setColliderPose(int collider, const Eigen::Isometry3d& T_world_body) {
  if (collider < 0 || collider >= colliderCount()) {
    throw InputError("", "setColliderPose", "collider", "an index below " + std::to_string(colliderCount()),
                     std::to_string(collider));
  }
  ColliderData& c = impl_->colliders[collider];
  if (!c.kinematic) throw InputError("", "collider " + std::to_string(collider), "pose", "a kinematic collider", "a static one");
  if (!T_world_body.matrix().allFinite()) {
    throw InputError("", "collider " + std::to_string(collider), "pose", "a finite pose", "non-finite entries");
  }
  c.target = T_world_body;
}

Eigen::Isometry3d RopeWorld::colliderPose(int collider) const { return impl_->colliders.at(collider).pose; }

void RopeWorld::step(double dt) {
  if (!(dt > 0.0) || !std::isfinite(dt)) throw InputError("", "RopeWorld::step", "dt", "a finite time > 0 s", numberText(dt));
  impl_->step(dt);
}

SettleResult RopeWorld::settle(const SettleParams& params) {
  if (!(params.window_s > 0.0) || !(params.max_time_s > 0.0) || !(params.speed_tolerance_m_per_s > 0.0) ||
      !(params.damping_per_s >= 0.0)) {
    throw InputError("", "settle parameters", "window_s, max_time_s, speed_tolerance_m_per_s, damping_per_s",
                     "positive values", "a value out of range");
  }
  const auto t0 = std::chrono::steady_clock::now();
  Impl& im = *impl_;
  SettleResult out;
  if (im.ropes.empty()) {
    out.converged = true;
    return out;
  }
  im.damping_override = params.damping_per_s;
  std::vector<std::vector<Vec3>> before(im.ropes.size());
  for (std::size_t r = 0; r < im.ropes.size(); ++r) before[r] = im.nodes(static_cast<int>(r));
  const double start = im.time;
  while (im.time - start < params.max_time_s - 1e-12) {
    im.step(params.window_s);
    out.steps += std::max(1L, static_cast<long>(std::ceil(params.window_s / im.params.time_step_s - 1e-9)));
    double speed = 0.0;
    bool finite = true;
    for (std::size_t r = 0; r < im.ropes.size(); ++r) {
      std::vector<Vec3> now = im.nodes(static_cast<int>(r));
      for (std::size_t i = 0; i < now.size(); ++i) {
        finite = finite && now[i].allFinite();
        speed = std::max(speed, (now[i] - before[r][i]).norm() / params.window_s);
      }
      before[r] = std::move(now);
    }
    out.max_node_speed_m_per_s = finite ? speed : std::numeric_limits<double>::quiet_NaN();
    if (!finite) break;
    if (speed < params.speed_tolerance_m_per_s) {
      out.converged = true;
      break;
    }
  }
  im.damping_override = -1.0;
  out.time_s = im.time - start;
  for (int r = 0; r < ropeCount(); ++r) {
    out.ropes.push_back(im.status(r));
    out.max_stretch = std::max(out.max_stretch, std::abs(out.ropes.back().stretch));
    out.min_clearance_m = std::min(out.min_clearance_m, out.ropes.back().min_clearance_m);
  }
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

std::vector<Eigen::Vector3d> RopeWorld::ropeNodes(int rope) const { return impl_->nodes(rope); }

Eigen::Vector3d RopeWorld::clampPoint(int rope, int end) const {
  const RopeData& r = impl_->ropes.at(rope);
  const Pin& pin = end == 0 ? r.pins.front() : r.pins.back();
  std::vector<Eigen::Isometry3d> poses;
  for (const ColliderData& c : impl_->colliders) poses.push_back(c.pose);
  return impl_->pinTarget(pin, poses);
}

RopeStatus RopeWorld::ropeStatus(int rope) const { return impl_->status(rope); }

std::vector<NodeContact> RopeWorld::ropeContacts(int rope, double tolerance_m) const {
  const Impl& im = *impl_;
  const RopeData& r = im.ropes.at(rope);
  const btSoftBody& sb = *r.body;
  const double radius = r.params.radius_m - im.params.collider_margin_m;
  const int n = sb.m_nodes.size();
  std::vector<NodeContact> best(n);
  for (int c = 0; c < static_cast<int>(im.colliders.size()); ++c) {
    for (const PieceBody& pb : im.colliders[c].pieces) {
      btVector3 lo, hi;
      pb.body->getAabb(lo, hi);
      const Vec3 grow = Vec3::Constant(radius + tolerance_m);
      const Vec3 blo = fromBt(lo) - grow, bhi = fromBt(hi) + grow;
      for (int i = r.first_free; i <= r.last_free; ++i) {
        if (sb.m_nodes[i].m_battach) continue;
        const Vec3 x = fromBt(sb.m_nodes[i].m_x);
        if ((x.array() < blo.array()).any() || (x.array() > bhi.array()).any()) continue;
        // GJK's distance is at least the plane bound minus the piece's margin.
        const Vec3 local = fromBt(pb.body->getWorldTransform().invXform(sb.m_nodes[i].m_x));
        if (pb.planes->boundExceeds(local, radius + tolerance_m + im.params.collider_margin_m + 1e-9)) continue;
        btGjkEpaSolver2::sResults res;
        const double d = btGjkEpaSolver2::SignedDistance(sb.m_nodes[i].m_x, 0.0, pb.shape.get(),
                                                         pb.body->getWorldTransform(), res) - radius;
        if (d <= tolerance_m && (best[i].collider < 0 || d < best[i].clearance_m)) best[i] = {i, c, d};
      }
    }
  }
  std::vector<NodeContact> out;
  for (const NodeContact& nc : best)
    if (nc.collider >= 0) out.push_back(nc);
  return out;
}

double RopeWorld::ropeRestLinkLength(int rope) const { return impl_->ropes.at(rope).rest; }
const std::string& RopeWorld::colliderName(int collider) const { return impl_->colliders.at(collider).name; }
double RopeWorld::time() const { return impl_->time; }
int RopeWorld::colliderCount() const { return static_cast<int>(impl_->colliders.size()); }
int RopeWorld::colliderPieceCount(int collider) const {
  return static_cast<int>(impl_->colliders.at(collider).pieces.size());
}
int RopeWorld::ropeCount() const { return static_cast<int>(impl_->ropes.size()); }
const RopeWorldParams& RopeWorld::params() const { return impl_->params; }

DrapeResult drapeRope(const RopeParams& rope, const RopeEnd& a, const RopeEnd& b,
                      const std::vector<Collider>& colliders, const RopeWorldParams& world,
                      const SettleParams& settle, const std::vector<Eigen::Vector3d>& initial_centerline) {
  RopeWorld w(world);
  for (const Collider& c : colliders) w.addCollider(c);
  w.addRope(rope, a, b, initial_centerline);
  DrapeResult out;
  out.settle = w.settle(settle);
  out.centerline = w.ropeNodes(0);
  return out;
}

}  // namespace twin::sim
