#include "reconstruction/chain_refinement.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "reconstruction/internal/chain_model.h"
#include "reconstruction/internal/scan_normals.h"
#include "reconstruction/link_surface_distance.h"
#include "twin/core/error.h"

namespace twin {
namespace {

constexpr std::size_t kBlock = 2048;  // fixed blocks, summed in order: same sums with any thread count

struct LinkSurface {
  std::unique_ptr<TriangleDistanceTree> tree;  // link frame
  std::vector<Eigen::Vector3d> normals;        // per triangle, link frame (zero if degenerate)
  Eigen::AlignedBox3d box;                     // of the mesh, link frame
};

// The scan points that can match an active link in the coming iterations: those within `reach` of
// an active link's box at the poses T_ref. A link moved rigidly since then moves every point of its
// box by no more than it moves one of the box's corners (the displacement is affine in the point,
// so its length is convex and peaks at a vertex). While that bound plus the trim stays within
// reach, no point left out can lie within the trim of a link surface, so the correspondences are
// the ones a pass over every point finds; beyond it the set is rebuilt. Most of the cropped sphere
// is floor, fences, tables and harnesses, and a sequential stage has one link group active.
struct ScanCull {
  std::vector<std::uint32_t> items;     // scan point indices, increasing
  std::vector<Eigen::Isometry3d> T_ref;  // link poses the set was built at
  double reach = -1.0;                   // < 0: not built
};

// Normal equations of one block of correspondences.
struct Partial {
  Eigen::MatrixXd H;
  Eigen::VectorXd g;
  Eigen::VectorXd motion;  // sum w |dx/dq_j|^2 (observability denominator)
  double cost = 0.0, weight = 0.0, wr2 = 0.0;
  std::size_t count = 0;  // correspondences
  double scan_rho = 0.0;       // rho of the matched scan points
  std::size_t scan_items = 0;  // scan points looked at (matched or not)
  std::vector<double> link_r2;
  std::vector<std::size_t> link_n;
  explicit Partial(int n, std::size_t links)
      : H(Eigen::MatrixXd::Zero(n, n)), g(Eigen::VectorXd::Zero(n)), motion(Eigen::VectorXd::Zero(n - 6)),
        link_r2(links, 0.0), link_n(links, 0) {}
  void add(const Partial& o) {
    H += o.H;
    g += o.g;
    motion += o.motion;
    cost += o.cost;
    weight += o.weight;
    count += o.count;
    wr2 += o.wr2;
    scan_rho += o.scan_rho;
    scan_items += o.scan_items;
    for (std::size_t l = 0; l < link_r2.size(); ++l) {
      link_r2[l] += o.link_r2[l];
      link_n[l] += o.link_n[l];
    }
  }
};

bool facesAny(const Eigen::Vector3d& n, const Eigen::Vector3d& x, const std::vector<Eigen::Vector3d>& stations) {
  if (stations.empty()) return true;
  for (const Eigen::Vector3d& s : stations)
    if (n.dot(s - x) > 0.0) return true;
  return false;
}

}  // namespace

struct ChainRefinement::Impl {
  const RobotModel& robot;
  const LinkSurfaceSamples& samples;
  const FitScan& scan;
  std::unique_ptr<PointKdTree> scan_tree;
  std::vector<LinkSurface> surfaces;
  // Per scan point, the link and triangle it matched at the last linearization (-1: none). The
  // chain moves little from one linearization to the next, so that triangle's distance bounds the
  // search from the start (the KR210's refinement 12 % faster). The answer is the one a search from
  // d_max gives: every bound stays at or above the true nearest distance. Written only by the
  // item's own block, so the same with any thread count.
  mutable std::vector<std::int32_t> warm_link, warm_triangle;
  // Likewise per link sample, the scan point it matched last (-1: none).
  mutable std::vector<std::vector<std::int64_t>> warm_point;
  std::size_t sparse_points = 0;  // scan points flagged sparse
  // FitScan::estimate_normals: the normals estimated so far.
  std::unique_ptr<fit::ScanNormalEstimator> estimator;
  mutable std::vector<Eigen::Vector3d> lazy_normals;
  mutable std::vector<std::uint8_t> normal_known;

  Impl(const RobotModel& r, const LinkSurfaceSamples& s, const FitScan& sc) : robot(r), samples(s), scan(sc) {
    scan_tree = std::make_unique<PointKdTree>(scan.points);
    warm_link.assign(scan.points.size(), -1);
    warm_triangle.assign(scan.points.size(), -1);
    for (std::uint8_t f : scan.sparse) sparse_points += f ? 1 : 0;
    if (scan.estimate_normals && !scan.points.empty()) {
      estimator = std::make_unique<fit::ScanNormalEstimator>(scan.points);
      lazy_normals.assign(scan.points.size(), Eigen::Vector3d::Zero());
      normal_known.assign(scan.points.size(), 0);
    }
    warm_point.resize(samples.links.size());
    for (std::size_t l = 0; l < samples.links.size(); ++l) warm_point[l].assign(samples.links[l].size(), -1);
    surfaces.resize(robot.links.size());
    for (std::size_t l = 0; l < robot.links.size(); ++l) {
      const Mesh& mesh = linkSurfaceMesh(robot, l);
      if (mesh.triangles.empty()) continue;
      for (const Eigen::Vector3i& t : mesh.triangles) {
        const Eigen::Vector3d n = (mesh.vertices[std::size_t(t[1])] - mesh.vertices[std::size_t(t[0])])
                                      .cross(mesh.vertices[std::size_t(t[2])] - mesh.vertices[std::size_t(t[0])]);
        const double len = n.norm();
        surfaces[l].normals.push_back(len > 0.0 ? Eigen::Vector3d(n / len) : Eigen::Vector3d::Zero());
      }
      for (const Eigen::Vector3d& v : mesh.vertices) surfaces[l].box.extend(v);
      surfaces[l].tree = std::make_unique<TriangleDistanceTree>(
          mesh.vertices, mesh.triangles, std::vector<std::int32_t>(mesh.triangles.size(), std::int32_t(l)));
    }
  }

  std::vector<int> activeLinks(const std::vector<std::uint8_t>& active) const {
    std::vector<int> links;
    for (std::size_t l = 0; l < robot.links.size(); ++l)
      if (active[l] && surfaces[l].tree) links.push_back(int(l));
    return links;
  }

  // The farthest any point of an active link's box has moved since the cull was built.
  double cullMotion(const ScanCull& cull, const fit::PosedChain& chain, const std::vector<int>& links) const {
    double motion = 0.0;
    for (int l : links) {
      const Eigen::AlignedBox3d& b = surfaces[std::size_t(l)].box;
      const Eigen::Isometry3d& A = chain.T_world_links[std::size_t(l)];
      const Eigen::Isometry3d& R = cull.T_ref[std::size_t(l)];
      for (int c = 0; c < 8; ++c) {
        const Eigen::Vector3d v = b.corner(Eigen::AlignedBox3d::CornerType(c));
        motion = std::max(motion, (A * v - R * v).norm());
      }
    }
    return motion;
  }

  void buildCull(ScanCull& cull, const fit::PosedChain& chain, const std::vector<int>& links, double reach) const {
    const std::size_t np = scan.points.size();
    std::vector<Eigen::Isometry3d> T_link_world(robot.links.size());
    for (int l : links) T_link_world[std::size_t(l)] = chain.T_world_links[std::size_t(l)].inverse();
    std::vector<std::uint8_t> keep(np, 0);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, np, kBlock), [&](const tbb::blocked_range<std::size_t>& r) {
      for (std::size_t i = r.begin(); i != r.end(); ++i) {
        for (int l : links) {
          if (surfaces[std::size_t(l)].box.exteriorDistance(T_link_world[std::size_t(l)] * scan.points[i]) <= reach) {
            keep[i] = 1;
            break;
          }
        }
      }
    });
    cull.items.clear();
    for (std::size_t i = 0; i < np; ++i)
      if (keep[i]) cull.items.push_back(std::uint32_t(i));
    cull.T_ref = chain.T_world_links;
    cull.reach = reach;
  }

  // RefinementParams::verify_scan_cull: no point left out lies within d_max of an active link.
  void verifyCull(const ScanCull& cull, const fit::PosedChain& chain, const std::vector<int>& links, double d_max) const {
    std::vector<std::uint8_t> in(scan.points.size(), 0);
    for (std::uint32_t i : cull.items) in[i] = 1;
    std::vector<Eigen::Isometry3d> T_link_world(robot.links.size());
    for (int l : links) T_link_world[std::size_t(l)] = chain.T_world_links[std::size_t(l)].inverse();
    for (std::size_t i = 0; i < scan.points.size(); ++i) {
      if (in[i]) continue;
      for (int l : links) {
        const Eigen::Vector3d p = T_link_world[std::size_t(l)] * scan.points[i];
        if (surfaces[std::size_t(l)].tree->nearest(p, d_max).triangle >= 0) {
          throw InternalError("ChainRefinement: the scan cull left out point " + std::to_string(i) + ", within " +
                              std::to_string(d_max) + " m of link " + std::to_string(l));
        }
      }
    }
  }

  // One linearization at the current state, trim d_max and kernel scale k, over the scan points of
  // `cull` (the others lie beyond the trim of every active link).
  Partial linearize(const fit::PosedChain& chain, const std::vector<std::uint8_t>& active,
                    const std::vector<int>& active_links, const ScanCull& cull, double d_max, double k,
                    double m2s_weight, bool sparse_only, double min_agreement) const {
    const int n = 6 + robot.dof();
    const std::size_t nl = robot.links.size();
    std::vector<Eigen::Isometry3d> T_link_world(nl);
    for (std::size_t l = 0; l < nl; ++l) T_link_world[l] = chain.T_world_links[l].inverse();
    const double k2 = k * k;

    // Work items: scan points first, then the samples of the active links.
    std::vector<std::pair<int, std::size_t>> sample_items;
    for (int l : active_links)
      for (std::size_t i = 0; i < samples.links[std::size_t(l)].size(); ++i) sample_items.emplace_back(l, i);
    const std::size_t n_scan = cull.items.size();
    const std::size_t total = n_scan + sample_items.size();
    const std::size_t blocks = (total + kBlock - 1) / kBlock;
    std::vector<Partial> parts(blocks, Partial(n, nl));

    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, blocks), [&](const tbb::blocked_range<std::size_t>& br) {
      Eigen::RowVectorXd row(n);
      for (std::size_t b = br.begin(); b != br.end(); ++b) {
        Partial& P = parts[b];
        for (std::size_t item = b * kBlock; item < std::min(total, (b + 1) * kBlock); ++item) {
          int link = -1;
          double r = 0.0, scale = 1.0;
          Eigen::Vector3d x, nw;
          row.setZero();
          if (item < n_scan) {
            const std::size_t point = cull.items[item];
            if (sparse_only && !scan.sparse[point]) continue;
            const Eigen::Vector3d& p = scan.points[point];
            SurfaceNearest best;
            best.distance = d_max;
            const std::int32_t wl = warm_link[point];
            if (wl >= 0 && active[std::size_t(wl)] && surfaces[std::size_t(wl)].tree) {
              // Widened by a relative 1e-12 so that rounding in the trees' squared bound cannot
              // lose the warm triangle itself.
              const double dw = surfaces[std::size_t(wl)].tree->distanceToTriangle(warm_triangle[point], T_link_world[std::size_t(wl)] * p);
              best.distance = std::min(d_max, dw * (1.0 + 1e-12) + 1e-300);
            }
            for (int l : active_links) {
              const SurfaceNearest s = surfaces[std::size_t(l)].tree->nearest(T_link_world[std::size_t(l)] * p, best.distance);
              if (s.triangle >= 0 && s.distance <= best.distance) best = s;
            }
            warm_link[point] = best.triangle >= 0 ? best.tag : -1;
            warm_triangle[point] = best.triangle;
            if (best.triangle < 0) continue;
            link = best.tag;
            const Eigen::Isometry3d& T = chain.T_world_links[std::size_t(link)];
            nw = T.linear() * surfaces[std::size_t(link)].normals[std::size_t(best.triangle)];
            if (nw.isZero()) continue;
            const std::int32_t st = scan.station[point];
            if (st >= 0 && nw.dot(scan.stations[std::size_t(st)] - p) <= 0.0) continue;  // back face
            if (estimator) {
              // Written only by this item's block, like the warm arrays.
              if (!normal_known[point]) lazy_normals[point] = estimator->at(point), normal_known[point] = 1;
              const Eigen::Vector3d& normal = lazy_normals[point];
              if (!normal.isZero() && std::abs(normal.dot(nw)) < min_agreement) continue;
            }
            x = T * best.point;
            r = nw.dot(p - x);
            fit::addNormalRow(chain, link, x, nw, row);
            row = -row;
          } else {
            const auto [l, i] = sample_items[item - n_scan];
            const LinkSamples& ls = samples.links[std::size_t(l)];
            const Eigen::Isometry3d& T = chain.T_world_links[std::size_t(l)];
            x = T * ls.points[i];
            nw = T.linear() * ls.normals[i];
            if (!facesAny(nw, x, scan.stations)) continue;
            std::int64_t& warm = warm_point[std::size_t(l)][i];
            const double bound = warm >= 0 ? std::min(d_max, (x - scan.points[std::size_t(warm)]).norm() * (1.0 + 1e-12) + 1e-300) : d_max;
            const PointNearest pn = scan_tree->nearest(x, bound);
            warm = pn.index;
            if (pn.index < 0) continue;
            link = l;
            r = nw.dot(x - scan.points[std::size_t(pn.index)]);
            fit::addNormalRow(chain, link, x, nw, row);
            scale = m2s_weight;
          }
          const double w = scale * (k2 / (k2 + r * r)) * (k2 / (k2 + r * r));
          P.H.selfadjointView<Eigen::Lower>().rankUpdate(row.transpose(), w);
          P.g += w * r * row.transpose();
          P.cost += scale * (r * r * k2 / (k2 + r * r));  // Geman-McClure rho
          P.weight += w;
          ++P.count;
          P.wr2 += w * r * r;
          fit::addMotionNorms(chain, link, x, w, P.motion);
          if (item < n_scan) {
            P.link_r2[std::size_t(link)] += r * r;
            ++P.link_n[std::size_t(link)];
            P.scan_rho += r * r * k2 / (k2 + r * r);
          }
        }
      }
    });
    Partial sum(n, nl);
    for (const Partial& p : parts) sum.add(p);
    // Every scan point counts as looked at, matched or not, culled or not (scan_cost).
    sum.scan_items = sparse_only ? sparse_points : scan.points.size();
    const Eigen::MatrixXd full = sum.H.selfadjointView<Eigen::Lower>();
    sum.H = full;
    return sum;
  }
};

ChainRefinement::ChainRefinement(const RobotModel& robot, const LinkSurfaceSamples& samples, const FitScan& scan)
    : impl_(std::make_unique<Impl>(robot, samples, scan)) {
  if (samples.links.size() != robot.links.size()) throw InternalError("ChainRefinement: samples of another robot");
  if (scan.station.size() != scan.points.size()) throw InternalError("ChainRefinement: one station per point");
  if (!scan.sparse.empty() && scan.sparse.size() != scan.points.size())
    throw InternalError("ChainRefinement: one sparse flag per point");
}

ChainRefinement::~ChainRefinement() = default;

Eigen::MatrixXd ChainRefinement::freeBasis(const std::vector<std::uint8_t>& free) {
  int m = 0;
  for (std::uint8_t f : free) m += f ? 1 : 0;
  Eigen::MatrixXd B = Eigen::MatrixXd::Zero(Eigen::Index(free.size()), m);
  for (std::size_t c = 0, k = 0; c < free.size(); ++c)
    if (free[c]) B(Eigen::Index(c), Eigen::Index(k++)) = 1.0;
  return B;
}

RefinementResult ChainRefinement::refine(const Eigen::Isometry3d& T_world_base, const Eigen::VectorXd& q0,
                                         const Eigen::MatrixXd& basis, const std::vector<std::uint8_t>& active,
                                         const RefinementParams& prm) const {
  const RobotModel& robot = impl_->robot;
  const int n = 6 + robot.dof();
  if (q0.size() != robot.dof() || basis.rows() != n || active.size() != robot.links.size())
    throw InternalError("ChainRefinement::refine: sizes do not match the robot");
  if (prm.max_distance_schedule_m.empty() || prm.max_iterations_per_level < 1 || prm.max_iterations_final < 1)
    throw InternalError("ChainRefinement::refine: empty schedule");
  const Eigen::MatrixXd& B = basis;
  const bool any_free = B.cols() > 0;

  RefinementResult out;
  out.T_world_base = T_world_base;
  out.q = q0;
  out.converged = false;
  Partial last(n, robot.links.size());
  const std::vector<int> active_links = impl_->activeLinks(active);
  ScanCull cull;
  for (std::size_t level = 0; level < prm.max_distance_schedule_m.size(); ++level) {
    const double d_max = prm.max_distance_schedule_m[level];
    const bool final_level = level + 1 == prm.max_distance_schedule_m.size();
    const int cap = final_level ? std::max(prm.max_iterations_final, 1) : prm.max_iterations_per_level;
    const double k = std::max(prm.kernel_scale_min_m, prm.kernel_scale_fraction * d_max);
    bool level_converged = false;
    double previous_cost = -1.0;
    for (int it = 0; it < cap; ++it) {
      const fit::PosedChain chain = fit::poseChain(robot, out.T_world_base, out.q);
      const bool sparse_only = !impl_->scan.sparse.empty() && d_max > prm.sparse_above_m;
      if (cull.reach < 0.0 || impl_->cullMotion(cull, chain, active_links) + d_max > cull.reach) {
        impl_->buildCull(cull, chain, active_links, 2.0 * d_max + prm.scan_cull_slack_m);
        ++out.scan_cull_builds;
      }
      if (prm.verify_scan_cull) impl_->verifyCull(cull, chain, active_links, d_max);
      last = impl_->linearize(chain, active, active_links, cull, d_max, k, prm.model_to_scan_weight, sparse_only,
                              prm.min_normal_agreement);
      ++out.iterations;
      if (!any_free || last.weight <= 0.0) {
        level_converged = true;
        break;
      }
      const double cost = last.count ? last.cost / double(last.count) : 0.0;
      const bool cost_settled = previous_cost >= 0.0 && previous_cost - cost <= prm.relative_cost_tolerance * previous_cost;
      previous_cost = cost;
      // Floors on the diagonal, in the full coordinates, so that a direction the data hardly sees
      // (a round flange's roll) is damped instead of taking a huge step on noise: a joint's at
      // observability_floor of the motion it gives its matched points (the observability ratio's
      // denominator), the base's at damping_floor of its mean. A floor relative to the mean of
      // all parameters damped a small wrist (a FANUC's joint 5: 3e-5 of the mean, observability
      // 0.13) thirty-fold, and its steps crawled below the convergence tolerance 1 degree short.
      Eigen::VectorXd floor = Eigen::VectorXd::Zero(n);
      const Eigen::VectorXd full_diag = last.H.diagonal();
      const double base_mean = full_diag.head<6>().mean();
      for (int a = 0; a < 6; ++a) floor[a] = std::max(0.0, prm.damping_floor * base_mean - full_diag[a]);
      for (int j = 0; j < robot.dof(); ++j)
        floor[6 + j] = std::max(0.0, prm.observability_floor * last.motion[j] - full_diag[6 + j]);
      // Normal equations in the free coordinates: delta = B * d.
      const Eigen::VectorXd raw_diag = (B.transpose() * last.H * B).diagonal();
      Eigen::MatrixXd H = B.transpose() * (last.H + Eigen::MatrixXd(floor.asDiagonal())) * B;
      const Eigen::VectorXd g = B.transpose() * last.g;
      H.diagonal() += prm.damping * H.diagonal();  // Marquardt scaling
      const Eigen::VectorXd step = H.ldlt().solve(-g);
      if (!step.allFinite()) break;
      // How far the step moves the matched surfaces, RMS along their normals, per parameter.
      double surface_motion = 0.0;
      for (Eigen::Index a = 0; a < step.size(); ++a)
        surface_motion = std::max(surface_motion, std::abs(step[a]) * std::sqrt(std::max(0.0, raw_diag[a]) / last.weight));
      const Eigen::VectorXd delta = B * step;
      const Eigen::Matrix<double, 6, 1> twist = delta.head<6>();
      out.q += delta.tail(robot.dof());
      out.T_world_base = fit::applyBaseTwist(out.T_world_base, twist);
      fit::clampToLimits(robot, out.q);
      if (cost_settled && surface_motion < prm.surface_motion_tolerance_m) {
        level_converged = true;
        break;
      }
    }
    if (final_level) out.converged = level_converged;
  }
  out.cost = last.weight > 0.0 ? last.cost / last.weight : 0.0;
  {
    std::size_t matched = 0;
    for (std::size_t n_l : last.link_n) matched += n_l;
    const double k = std::max(prm.kernel_scale_min_m, prm.kernel_scale_fraction * prm.max_distance_schedule_m.back());
    out.scan_cost = last.scan_items ? (last.scan_rho + k * k * double(last.scan_items - matched)) / double(last.scan_items) : 0.0;
  }
  out.links.resize(robot.links.size());
  for (std::size_t l = 0; l < robot.links.size(); ++l) {
    out.links[l].inliers = last.link_n[l];
    out.links[l].rms_m = last.link_n[l] ? std::sqrt(last.link_r2[l] / double(last.link_n[l])) : 0.0;
  }
  out.joint_observability = Eigen::VectorXd::Zero(robot.dof());
  out.joint_std_rad = Eigen::VectorXd::Constant(robot.dof(), std::numeric_limits<double>::infinity());
  for (int j = 0; j < robot.dof(); ++j)
    if (last.motion[j] > 0.0) out.joint_observability[j] = last.H(6 + j, 6 + j) / last.motion[j];
  if (any_free && last.weight > 0.0) {
    // Covariance of the free coordinates, mapped back: cov(delta) = B cov(d) B^T.
    const Eigen::MatrixXd Hr = B.transpose() * last.H * B;
    const double sigma2 = last.wr2 / last.weight;
    const Eigen::MatrixXd cov = B * (sigma2 * Hr.completeOrthogonalDecomposition().pseudoInverse()) * B.transpose();
    for (int j = 0; j < robot.dof(); ++j)
      if (B.row(6 + j).squaredNorm() > 0.0) out.joint_std_rad[j] = std::sqrt(std::max(0.0, cov(6 + j, 6 + j)));
  }
  return out;
}

}  // namespace twin
