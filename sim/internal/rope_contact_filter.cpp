#include "sim/internal/rope_contact_filter.h"

#include <BulletCollision/BroadphaseCollision/btCollisionAlgorithm.h>
#include <BulletCollision/CollisionDispatch/btCollisionCreateFunc.h>
#include <BulletCollision/CollisionDispatch/btCollisionDispatcher.h>
#include <BulletCollision/CollisionDispatch/btCollisionObjectWrapper.h>
#include <BulletSoftBody/btSoftBody.h>
#include <BulletSoftBody/btSoftBodyInternals.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <new>

namespace twin::sim::internal {

double HullPlanes::lowerBound(const Eigen::Vector3d& x) const {
  double m = -std::numeric_limits<double>::infinity();
  for (const Eigen::Vector4d& p : planes) m = std::max(m, p.head<3>().dot(x) - p[3]);
  return m;
}

bool HullPlanes::boundExceeds(const Eigen::Vector3d& x, double d) const {
  for (const Eigen::Vector4d& p : planes)
    if (p.head<3>().dot(x) - p[3] > d) return true;
  return false;
}

HullPlanes hullPlanes(const Mesh& hull) {
  HullPlanes out;
  if (hull.vertices.empty()) return out;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  Eigen::AlignedBox3d box;
  for (const Eigen::Vector3d& v : hull.vertices) {
    centroid += v;
    box.extend(v);
  }
  centroid /= static_cast<double>(hull.vertices.size());
  const double tiny = 1e-12 * box.sizes().squaredNorm();  // twice the area of a degenerate triangle
  for (const Eigen::Vector3i& t : hull.triangles) {
    const Eigen::Vector3d& a = hull.vertices[t[0]];
    Eigen::Vector3d n = (hull.vertices[t[1]] - a).cross(hull.vertices[t[2]] - a);
    const double len = n.norm();
    if (!(len > tiny)) continue;
    n /= len;
    if (n.dot(a - centroid) < 0.0) n = -n;
    double o = -std::numeric_limits<double>::infinity();
    for (const Eigen::Vector3d& v : hull.vertices) o = std::max(o, n.dot(v));
    out.planes.emplace_back(n.x(), n.y(), n.z(), o);
  }
  return out;
}

void attachHullPlanes(btCollisionShape& shape, const HullPlanes& planes) {
  shape.setUserPointer(const_cast<HullPlanes*>(&planes));
}

namespace {

// Round-off allowance of the skip test (m). GJK's distance is |w1 - w0| - margin with w0 a point
// of the hull, so it never falls below the true distance; this only covers the arithmetic.
constexpr double kTolerance = 1e-6;

// Bullet's node collider (btSoftBodyInternals.h) with the bound in front of its DoNode.
struct FilteredNodeCollide : btSoftColliders::CollideSDF_RS {
  const HullPlanes* planes = nullptr;
  btTransform T_world_piece;
  double reach = 0.0;  // sqrt(3) voxel + the piece's margin + kTolerance

  void Process(const btDbvtNode* leaf) override {
    btSoftBody::Node& n = *static_cast<btSoftBody::Node*>(leaf->data);
    const btScalar margin = n.m_im > 0 ? dynmargin : stamargin;
    const btVector3 x = T_world_piece.invXform(n.m_x);
    if (planes->boundExceeds(Eigen::Vector3d(x.x(), x.y(), x.z()), margin + reach)) return;
    DoNode(n);
  }
};

// The SDF_RS branch of btSoftBody::defaultCollisionHandler(const btCollisionObjectWrapper*) with
// FilteredNodeCollide; anything else goes to that handler.
void collideRopeWithPiece(btSoftBody* rope, const btCollisionObjectWrapper* piece) {
  const btCollisionShape* shape = piece->getCollisionShape();
  const auto* planes = static_cast<const HullPlanes*>(shape->getUserPointer());
  if (!planes || planes->planes.empty() ||
      (rope->m_cfg.collisions & btSoftBody::fCollision::RVSmask) != btSoftBody::fCollision::SDF_RS) {
    rope->defaultCollisionHandler(piece);
    return;
  }
  const btScalar basemargin = rope->getCollisionShape()->getMargin();
  btVector3 mins, maxs;
  shape->getAabb(piece->getWorldTransform(), mins, maxs);
  ATTRIBUTE_ALIGNED16(btDbvtVolume) volume = btDbvtVolume::FromMM(mins, maxs);
  volume.Expand(btVector3(basemargin, basemargin, basemargin));
  FilteredNodeCollide docollide;
  docollide.psb = rope;
  docollide.m_colObj1Wrap = piece;
  docollide.m_rigidBody = const_cast<btRigidBody*>(btRigidBody::upcast(piece->getCollisionObject()));
  docollide.dynmargin = basemargin;  // Bullet adds a time margin it computes as exactly 0
  docollide.stamargin = basemargin;
  docollide.planes = planes;
  docollide.T_world_piece = piece->getWorldTransform();
  docollide.reach = std::sqrt(3.0) * rope->getWorldInfo()->m_sparsesdf.voxelsz + shape->getMargin() + kTolerance;
  rope->m_ndbvt.collideTV(rope->m_ndbvt.m_root, volume, docollide);
}

// btSoftRigidCollisionAlgorithm with collideRopeWithPiece in place of the soft-body solver's
// processCollision (which, for Bullet's default solver, calls defaultCollisionHandler).
class FilteredRopeAlgorithm : public btCollisionAlgorithm {
 public:
  FilteredRopeAlgorithm(const btCollisionAlgorithmConstructionInfo& ci, bool swapped)
      : btCollisionAlgorithm(ci), swapped_(swapped) {}

  void processCollision(const btCollisionObjectWrapper* body0, const btCollisionObjectWrapper* body1,
                        const btDispatcherInfo&, btManifoldResult*) override {
    const btCollisionObjectWrapper* soft = swapped_ ? body1 : body0;
    const btCollisionObjectWrapper* piece = swapped_ ? body0 : body1;
    btSoftBody* rope = const_cast<btSoftBody*>(btSoftBody::upcast(soft->getCollisionObject()));
    if (!rope) return;
    const btAlignedObjectArray<const btCollisionObject*>& off = rope->m_collisionDisabledObjects;
    if (off.findLinearSearch(piece->getCollisionObject()) != off.size()) return;
    collideRopeWithPiece(rope, piece);
  }
  btScalar calculateTimeOfImpact(btCollisionObject*, btCollisionObject*, const btDispatcherInfo&,
                                 btManifoldResult*) override {
    return 1;  // as Bullet's soft-rigid algorithm: no time of impact
  }
  void getAllContactManifolds(btManifoldArray&) override {}

 private:
  bool swapped_;
};

struct FilteredCreateFunc : btCollisionAlgorithmCreateFunc {
  explicit FilteredCreateFunc(bool swapped) { m_swapped = swapped; }
  btCollisionAlgorithm* CreateCollisionAlgorithm(btCollisionAlgorithmConstructionInfo& ci, const btCollisionObjectWrapper*,
                                                 const btCollisionObjectWrapper*) override {
    void* memory = ci.m_dispatcher1->allocateCollisionAlgorithm(sizeof(FilteredRopeAlgorithm));
    return new (memory) FilteredRopeAlgorithm(ci, m_swapped);
  }
};

}  // namespace

void useRopeContactFilter(btCollisionDispatcher& dispatcher) {
  // Stateless and shared by every dispatcher (they keep the pointers for their lifetime).
  static FilteredCreateFunc rope_first(false), piece_first(true);
  dispatcher.registerCollisionCreateFunc(SOFTBODY_SHAPE_PROXYTYPE, CONVEX_HULL_SHAPE_PROXYTYPE, &rope_first);
  dispatcher.registerCollisionCreateFunc(CONVEX_HULL_SHAPE_PROXYTYPE, SOFTBODY_SHAPE_PROXYTYPE, &piece_first);
}

}  // namespace twin::sim::internal
