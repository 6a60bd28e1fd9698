#include "sim/convex_pieces.h"

#include <LinearMath/btConvexHullComputer.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>

namespace twin::sim {
namespace {

using Vec3 = Eigen::Vector3d;
using Box = Eigen::AlignedBox3d;

double hullVolume(const Mesh& hull) { return hull.empty() ? 0.0 : std::abs(hull.signedVolume()); }

// Inside/outside voxels of a closed mesh (coordinates already in the principal frame), filled by
// ray parity along x through the centre of every (y, z) column, with prefix sums for box counts.
class VoxelGrid {
 public:
  VoxelGrid(const std::vector<Vec3>& v, const std::vector<Eigen::Vector3i>& tris, const Box& bounds,
            int along_longest) {
    const Vec3 ext = bounds.sizes();
    size_ = std::max(ext.maxCoeff(), 1e-9) / std::max(along_longest, 4);
    lo_ = bounds.min();
    for (int a = 0; a < 3; ++a) n_[a] = std::max(1, static_cast<int>(std::ceil(ext[a] / size_)));
    std::vector<unsigned char> inside(static_cast<std::size_t>(n_[0]) * n_[1] * n_[2], 0);
    // Bin triangles by the columns their yz bounding box covers.
    std::vector<std::vector<int>> columns(static_cast<std::size_t>(n_[1]) * n_[2]);
    for (int t = 0; t < static_cast<int>(tris.size()); ++t) {
      Box b;
      for (int k = 0; k < 3; ++k) b.extend(v[tris[t][k]]);
      const int j0 = std::max(0, static_cast<int>(std::floor((b.min().y() - lo_.y()) / size_ - 0.5)));
      const int j1 = std::min(n_[1] - 1, static_cast<int>(std::ceil((b.max().y() - lo_.y()) / size_ - 0.5)));
      const int k0 = std::max(0, static_cast<int>(std::floor((b.min().z() - lo_.z()) / size_ - 0.5)));
      const int k1 = std::min(n_[2] - 1, static_cast<int>(std::ceil((b.max().z() - lo_.z()) / size_ - 0.5)));
      for (int k = k0; k <= k1; ++k)
        for (int j = j0; j <= j1; ++j) columns[static_cast<std::size_t>(k) * n_[1] + j].push_back(t);
    }
    std::vector<std::pair<double, int>> hits;
    for (int k = 0; k < n_[2]; ++k) {
      for (int j = 0; j < n_[1]; ++j) {
        // A tiny irrational offset keeps column rays off vertices and edges of axis-aligned meshes.
        const double y = lo_.y() + (j + 0.5 + 1.234567e-5) * size_;
        const double z = lo_.z() + (k + 0.5 + 2.345671e-5) * size_;
        hits.clear();
        for (int t : columns[static_cast<std::size_t>(k) * n_[1] + j]) {
          const Vec3& a = v[tris[t][0]];
          const Vec3& b = v[tris[t][1]];
          const Vec3& c = v[tris[t][2]];
          // Barycentric coordinates of (y, z) in the yz projection; the sign of d is the sign of
          // the normal's x component: the ray (+x) leaves the solid through faces with d > 0.
          const double d = (b.y() - a.y()) * (c.z() - a.z()) - (c.y() - a.y()) * (b.z() - a.z());
          if (std::abs(d) < 1e-300) continue;
          const double u = ((y - a.y()) * (c.z() - a.z()) - (c.y() - a.y()) * (z - a.z())) / d;
          const double w = ((b.y() - a.y()) * (z - a.z()) - (y - a.y()) * (b.z() - a.z())) / d;
          if (u < 0.0 || w < 0.0 || u + w > 1.0) continue;
          hits.emplace_back(a.x() + u * (b.x() - a.x()) + w * (c.x() - a.x()), d > 0.0 ? -1 : 1);
        }
        // Winding number along the column (enter +1, leave -1): inside where it is positive, so
        // that overlapping closed shells (meshes appended from primitives) count as one solid.
        std::sort(hits.begin(), hits.end());
        int winding = 0;
        for (std::size_t h = 0; h + 1 < hits.size(); ++h) {
          winding += hits[h].second;
          if (winding <= 0) continue;
          const int i0 = std::max(0, static_cast<int>(std::ceil((hits[h].first - lo_.x()) / size_ - 0.5)));
          const int i1 = std::min(n_[0] - 1, static_cast<int>(std::floor((hits[h + 1].first - lo_.x()) / size_ - 0.5)));
          for (int i = i0; i <= i1; ++i) inside[index(i, j, k)] = 1;
        }
      }
    }
    // 3-D prefix sums: sum_[(i, j, k)] = inside voxels with indices < (i, j, k).
    sum_.assign(static_cast<std::size_t>(n_[0] + 1) * (n_[1] + 1) * (n_[2] + 1), 0);
    for (int k = 0; k < n_[2]; ++k)
      for (int j = 0; j < n_[1]; ++j)
        for (int i = 0; i < n_[0]; ++i) {
          sum_[sindex(i + 1, j + 1, k + 1)] =
              inside[index(i, j, k)] + sum_[sindex(i, j + 1, k + 1)] + sum_[sindex(i + 1, j, k + 1)] +
              sum_[sindex(i + 1, j + 1, k)] - sum_[sindex(i, j, k + 1)] - sum_[sindex(i, j + 1, k)] -
              sum_[sindex(i + 1, j, k)] + sum_[sindex(i, j, k)];
        }
  }

  double totalVolume() const { return static_cast<double>(sum_.back()) * size_ * size_ * size_; }

  // Volume of the inside voxels whose centres lie in the box.
  double volumeIn(const Box& box) const {
    int a0[3], a1[3];
    for (int a = 0; a < 3; ++a) {
      a0[a] = std::max(0, static_cast<int>(std::ceil((box.min()[a] - lo_[a]) / size_ - 0.5)));
      a1[a] = std::min(n_[a], static_cast<int>(std::floor((box.max()[a] - lo_[a]) / size_ - 0.5)) + 1);
      if (a1[a] <= a0[a]) return 0.0;
    }
    const long long c = sum_[sindex(a1[0], a1[1], a1[2])] - sum_[sindex(a0[0], a1[1], a1[2])] -
                        sum_[sindex(a1[0], a0[1], a1[2])] - sum_[sindex(a1[0], a1[1], a0[2])] +
                        sum_[sindex(a0[0], a0[1], a1[2])] + sum_[sindex(a0[0], a1[1], a0[2])] +
                        sum_[sindex(a1[0], a0[1], a0[2])] - sum_[sindex(a0[0], a0[1], a0[2])];
    return static_cast<double>(c) * size_ * size_ * size_;
  }

 private:
  std::size_t index(int i, int j, int k) const {
    return (static_cast<std::size_t>(k) * n_[1] + j) * n_[0] + i;
  }
  std::size_t sindex(int i, int j, int k) const {
    return (static_cast<std::size_t>(k) * (n_[1] + 1) + j) * (n_[0] + 1) + i;
  }
  Vec3 lo_;
  double size_ = 1.0;
  int n_[3] = {1, 1, 1};
  std::vector<long long> sum_;
};

// Inside test by the winding number along a ray (signed crossings), the majority of three skew
// directions (robust to a ray grazing an edge); overlapping shells count as one solid.
bool insideSolid(const Vec3& p, const std::vector<Vec3>& v, const std::vector<Eigen::Vector3i>& tris) {
  static const std::array<Vec3, 3> dirs = {Vec3(0.5773, 0.5774, 0.5775).normalized(),
                                           Vec3(-0.6123, 0.3711, 0.6981).normalized(),
                                           Vec3(0.2213, -0.8312, 0.5101).normalized()};
  int votes = 0;
  for (const Vec3& d : dirs) {
    int winding = 0;
    for (const auto& t : tris) {
      // Moller-Trumbore; det < 0 when the ray enters through an outward face.
      const Vec3 e1 = v[t[1]] - v[t[0]], e2 = v[t[2]] - v[t[0]];
      const Vec3 pv = d.cross(e2);
      const double det = e1.dot(pv);
      if (std::abs(det) < 1e-300) continue;
      const Vec3 tv = p - v[t[0]];
      const double u = tv.dot(pv) / det;
      if (u < 0.0 || u > 1.0) continue;
      const Vec3 qv = tv.cross(e1);
      const double w = d.dot(qv) / det;
      if (w < 0.0 || u + w > 1.0) continue;
      if (e2.dot(qv) / det > 0.0) winding += det < 0.0 ? 1 : -1;  // a face left ahead: p inside
    }
    votes += winding > 0 ? 1 : 0;
  }
  return votes >= 2;
}

// Sutherland-Hodgman clipping of a polygon against the box; appends the clipped vertices.
void clipToBox(std::vector<Vec3> poly, const Box& box, std::vector<Vec3>& out) {
  std::vector<Vec3> next;
  for (int axis = 0; axis < 3 && !poly.empty(); ++axis) {
    for (int side = 0; side < 2 && !poly.empty(); ++side) {
      const double bound = side == 0 ? box.min()[axis] : box.max()[axis];
      auto keep = [&](const Vec3& q) { return side == 0 ? q[axis] >= bound : q[axis] <= bound; };
      next.clear();
      for (std::size_t i = 0; i < poly.size(); ++i) {
        const Vec3& a = poly[i];
        const Vec3& b = poly[(i + 1) % poly.size()];
        const bool ka = keep(a), kb = keep(b);
        if (ka) next.push_back(a);
        if (ka != kb) {
          const double t = (bound - a[axis]) / (b[axis] - a[axis]);
          Vec3 q = a + t * (b - a);
          q[axis] = bound;
          next.push_back(q);
        }
      }
      poly.swap(next);
    }
  }
  out.insert(out.end(), poly.begin(), poly.end());
}

struct Region {
  Box box;
  std::vector<int> tris;  // triangles touching the box
  Mesh hull;              // in the principal frame
  double hull_volume = 0.0;
  double solid_volume = 0.0;
  double excess() const { return hull_volume - solid_volume; }
  double concavity() const { return hull_volume > 0.0 ? 1.0 - solid_volume / hull_volume : 0.0; }
};

class Decomposer {
 public:
  Decomposer(std::vector<Vec3> v, std::vector<Eigen::Vector3i> t, const ConvexPiecesParams& p)
      : v_(std::move(v)), t_(std::move(t)), params_(p) {
    for (const Vec3& q : v_) bounds_.extend(q);
    // A margin so that faces on the bounding box are strictly inside the first region.
    const double pad = 1e-6 * std::max(bounds_.sizes().maxCoeff(), 1e-9);
    bounds_.min().array() -= pad;
    bounds_.max().array() += pad;
    grid_ = std::make_unique<VoxelGrid>(v_, t_, bounds_, params_.voxels_along_longest);
  }

  Region make(const Box& box, const std::vector<int>& candidates) const {
    Region r;
    r.box = box;
    std::vector<Vec3> pts;
    for (int ti : candidates) {
      Box tb;
      for (int k = 0; k < 3; ++k) tb.extend(v_[t_[ti][k]]);
      if (!tb.intersects(box)) continue;
      const std::size_t before = pts.size();
      clipToBox({v_[t_[ti][0]], v_[t_[ti][1]], v_[t_[ti][2]]}, box, pts);
      if (pts.size() > before) r.tris.push_back(ti);
    }
    // Box corners inside the solid are extreme points of the region's solid too (a box wholly
    // inside the solid has no clipped surface at all).
    for (int c = 0; c < 8; ++c) {
      const Vec3 corner((c & 1) ? box.max().x() : box.min().x(), (c & 2) ? box.max().y() : box.min().y(),
                        (c & 4) ? box.max().z() : box.min().z());
      if (insideSolid(corner, v_, t_)) pts.push_back(corner);
    }
    if (pts.empty()) return r;
    r.hull = convexHullMesh(pts);
    if (r.hull.empty()) {  // flat or degenerate: keep the points as a (flat) piece anyway
      r.hull.vertices = pts;
    }
    r.hull_volume = hullVolume(r.hull);
    r.solid_volume = std::min(grid_->volumeIn(box), r.hull_volume);
    return r;
  }

  double solidVolume() const { return grid_->totalVolume(); }

  std::vector<Region> run(int& splits, bool& capped) const {
    const double mesh_volume = std::max(grid_->totalVolume(), 1e-300);
    std::vector<int> all(t_.size());
    for (int i = 0; i < static_cast<int>(all.size()); ++i) all[i] = i;
    std::vector<Region> regions{make(bounds_, all)};
    splits = 0;
    capped = false;
    for (;;) {
      // The piece with the largest excess volume that still needs splitting.
      int worst = -1;
      for (int i = 0; i < static_cast<int>(regions.size()); ++i) {
        const Region& r = regions[i];
        if (r.concavity() <= params_.max_concavity) continue;
        if (r.solid_volume < params_.min_piece_fraction * mesh_volume) continue;
        if (worst < 0 || r.excess() > regions[worst].excess()) worst = i;
      }
      if (worst < 0) break;
      if (static_cast<int>(regions.size()) >= params_.max_pieces) {
        capped = true;
        break;
      }
      Region parent = regions[worst];
      Box content;  // extent of the clipped geometry, where cuts make sense
      for (const Vec3& q : parent.hull.vertices) content.extend(q);
      double best = std::numeric_limits<double>::infinity();
      Region best_a, best_b;
      for (int axis = 0; axis < 3; ++axis) {
        for (double f : {0.5, 0.25, 0.75}) {
          const double cut = content.min()[axis] + f * (content.max()[axis] - content.min()[axis]);
          if (!(cut > parent.box.min()[axis] && cut < parent.box.max()[axis])) continue;
          Box ba = parent.box, bb = parent.box;
          ba.max()[axis] = cut;
          bb.min()[axis] = cut;
          Region ra = make(ba, parent.tris);
          Region rb = make(bb, parent.tris);
          const double total = ra.hull_volume + rb.hull_volume;
          if (total < best - 1e-15 * std::abs(best) || !std::isfinite(best)) {
            best = total;
            best_a = std::move(ra);
            best_b = std::move(rb);
          }
        }
      }
      if (!std::isfinite(best)) break;
      ++splits;
      regions.erase(regions.begin() + worst);
      if (!best_a.hull.vertices.empty()) regions.push_back(std::move(best_a));
      if (!best_b.hull.vertices.empty()) regions.push_back(std::move(best_b));
    }
    return regions;
  }

 private:
  std::vector<Vec3> v_;
  std::vector<Eigen::Vector3i> t_;
  ConvexPiecesParams params_;
  Box bounds_;
  std::unique_ptr<VoxelGrid> grid_;
};

}  // namespace

Mesh convexHullMesh(const std::vector<Vec3>& points) {
  Mesh out;
  if (points.size() < 4) return out;
  std::vector<double> coords;
  coords.reserve(points.size() * 3);
  for (const Vec3& p : points) coords.insert(coords.end(), {p.x(), p.y(), p.z()});
  btConvexHullComputer hc;
  hc.compute(coords.data(), 3 * static_cast<int>(sizeof(double)), static_cast<int>(points.size()), 0.0, 0.0);
  if (hc.vertices.size() < 4 || hc.faces.size() < 4) return out;
  // Bullet's hull works on a grid of 10216 steps per axis; its (rounded) vertices are kept: the
  // faces are then exactly planar and convex, and every input point lies within about one step.
  for (int i = 0; i < hc.vertices.size(); ++i) {
    out.vertices.emplace_back(hc.vertices[i].x(), hc.vertices[i].y(), hc.vertices[i].z());
  }
  for (int f = 0; f < hc.faces.size(); ++f) {
    const btConvexHullComputer::Edge* first = &hc.edges[hc.faces[f]];
    const int v0 = first->getSourceVertex();
    const btConvexHullComputer::Edge* e = first->getNextEdgeOfFace();
    while (e->getTargetVertex() != v0) {
      out.triangles.emplace_back(v0, e->getSourceVertex(), e->getTargetVertex());
      e = e->getNextEdgeOfFace();
    }
  }
  // Bullet's faces run counter-clockwise seen from outside; the check guards the convention.
  if (out.signedVolume() < 0.0) out.flipOrientation();
  if (!(out.signedVolume() > 0.0)) return Mesh{};
  return out;
}

ConvexPiecesResult convexPieces(const Mesh& mesh, const ConvexPiecesParams& params) {
  if (mesh.empty()) throw std::invalid_argument("convexPieces: empty mesh");
  const int nv = static_cast<int>(mesh.vertices.size());
  for (const Vec3& p : mesh.vertices) {
    if (!p.allFinite()) throw std::invalid_argument("convexPieces: non-finite vertex");
  }
  for (const auto& t : mesh.triangles) {
    if (t.minCoeff() < 0 || t.maxCoeff() >= nv) throw std::invalid_argument("convexPieces: index out of range");
  }
  ConvexPiecesResult result;
  result.mesh_volume = mesh.signedVolume();
  // Connected components (by shared vertices) are decomposed on their own: meshes appended from
  // primitives are mostly convex parts, and a component's voxel grid fits it tightly.
  std::vector<int> parent(nv);
  for (int i = 0; i < nv; ++i) parent[i] = i;
  auto find = [&](int i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  };
  for (const auto& t : mesh.triangles) {
    for (int k = 1; k < 3; ++k) {
      const int a = find(t[0]), b = find(t[k]);
      if (a != b) parent[std::max(a, b)] = std::min(a, b);
    }
  }
  std::vector<int> component_of(nv, -1), roots;
  std::vector<std::vector<Eigen::Vector3i>> component_tris;
  for (const auto& t : mesh.triangles) {
    const int root = find(t[0]);
    if (component_of[root] < 0) {
      component_of[root] = static_cast<int>(component_tris.size());
      component_tris.emplace_back();
    }
    component_tris[component_of[root]].push_back(t);
  }
  for (const std::vector<Eigen::Vector3i>& tris : component_tris) {
    // Compact vertices of this component.
    std::vector<int> local_index(nv, -1);
    std::vector<Vec3> verts;
    std::vector<Eigen::Vector3i> local_tris;
    for (const auto& t : tris) {
      Eigen::Vector3i lt;
      for (int k = 0; k < 3; ++k) {
        if (local_index[t[k]] < 0) {
          local_index[t[k]] = static_cast<int>(verts.size());
          verts.push_back(mesh.vertices[t[k]]);
        }
        lt[k] = local_index[t[k]];
      }
      local_tris.push_back(lt);
    }
    // Principal axes of the vertices: link parts are boxes, cylinders and bent arms whose natural
    // cut planes are perpendicular to these axes.
    Vec3 mean = Vec3::Zero();
    for (const Vec3& p : verts) mean += p;
    mean /= static_cast<double>(verts.size());
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (const Vec3& p : verts) cov += (p - mean) * (p - mean).transpose();
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
    Eigen::Matrix3d R = eig.eigenvectors();
    if (!R.allFinite()) R.setIdentity();
    if (R.determinant() < 0) R.col(0) = -R.col(0);
    for (Vec3& p : verts) p = R.transpose() * (p - mean);
    Decomposer dec(verts, local_tris, params);
    int splits = 0;
    bool capped = false;
    const std::vector<Region> regions = dec.run(splits, capped);
    result.splits += splits;
    result.reached_max_pieces = result.reached_max_pieces || capped;
    Eigen::Isometry3d back = Eigen::Isometry3d::Identity();
    back.linear() = R;
    back.translation() = mean;
    for (const Region& r : regions) {
      ConvexPiece piece;
      piece.hull = r.hull.transformed(back);
      piece.hull_volume = r.hull_volume;
      piece.solid_volume = r.solid_volume;
      result.hull_volume_sum += r.hull_volume;
      if (r.solid_volume >= params.min_piece_fraction * dec.solidVolume()) {
        result.max_concavity = std::max(result.max_concavity, r.concavity());
      }
      result.pieces.push_back(std::move(piece));
    }
  }
  return result;
}

}  // namespace twin::sim
