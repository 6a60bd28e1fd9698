#include "reconstruction/chain_coarse_search.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <functional>
#include <cmath>
#include <numeric>

#include "reconstruction/internal/chain_model.h"
#include "reconstruction/internal/score_curve_minima.h"
#include "twin/core/error.h"
#include "twin/core/kinematics.h"

namespace twin {
namespace {

constexpr double kDeg = M_PI / 180.0;

struct Scorer {
  const LinkSurfaceSamples& samples;
  const ScanDistanceField& field;
  const std::vector<Eigen::Vector3d>& stations;
  double tau;
  const StationOcclusion* occlusion = nullptr;
  double occluded_cost = 0.3;

  // Mean truncated-quadratic cost of the group's station-facing samples; 1 (the worst) when hardly
  // any sample faces a station, so that hiding a link from every scanner is never a good pose.
  double operator()(const std::vector<int>& links, const std::vector<Eigen::Isometry3d>& T, int stride = 1) const {
    double cost = 0.0;
    std::size_t visible = 0, total = 0;
    for (int l : links) {
      const LinkSamples& ls = samples.links[std::size_t(l)];
      const Eigen::Isometry3d& P = T[std::size_t(l)];
      total += (ls.size() + std::size_t(stride) - 1) / std::size_t(stride);
      for (std::size_t i = 0; i < ls.size(); i += std::size_t(stride)) {
        const Eigen::Vector3d x = P * ls.points[i];
        if (!stations.empty()) {
          const Eigen::Vector3d n = P.linear() * ls.normals[i];
          bool faces = false, seen = false;
          for (std::size_t k = 0; k < stations.size() && !seen; ++k) {
            if (!(n.dot(stations[k] - x) > 0.0)) continue;
            faces = true;
            seen = !occlusion || !occlusion->occluded(k, x);
          }
          if (!faces) continue;
          if (!seen) {
            cost += occluded_cost;
            ++visible;
            continue;
          }
        }
        const double d = std::min(field.distance(x), tau) / tau;
        cost += d * d;
        ++visible;
      }
    }
    if (total == 0) return 0.0;  // a group without geometry says nothing (flat)
    if (visible < std::max<std::size_t>(10, total / 10)) return 1.0;
    return cost / double(visible);
  }
};

struct BasePose {
  Eigen::Vector4d p = Eigen::Vector4d::Zero();  // dx, dy, dz (m), yaw (rad) in the rough base frame
  double score = 1e300;
};

Eigen::Isometry3d basePose(const Eigen::Isometry3d& T_rough, const Eigen::Vector4d& p) {
  Eigen::Isometry3d D = Eigen::Isometry3d::Identity();
  D.translation() = p.head<3>();
  D.linear() = Eigen::AngleAxisd(p[3], Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return T_rough * D;
}

using PoseScore = std::function<double(const Eigen::Isometry3d&)>;

// Scores of many base poses, in parallel, each into its own slot (same result with any threads).
void scoreBases(std::vector<BasePose>& poses, const PoseScore& score, const Eigen::Isometry3d& T_rough) {
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, poses.size(), 16),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      for (std::size_t i = r.begin(); i != r.end(); ++i) poses[i].score = score(basePose(T_rough, poses[i].p));
                    });
}

bool separated(const Eigen::Vector4d& a, const Eigen::Vector4d& b, double dist_m, double yaw_rad) {
  return (a.head<3>() - b.head<3>()).norm() > dist_m || std::abs(a[3] - b[3]) > yaw_rad;
}

// Greedy non-maximum suppression: best first, each kept pose farther than the separation from all
// kept before it.
std::vector<BasePose> distinctBest(std::vector<BasePose> poses, std::size_t count, double dist_m, double yaw_rad) {
  std::stable_sort(poses.begin(), poses.end(), [](const BasePose& a, const BasePose& b) { return a.score < b.score; });
  std::vector<BasePose> out;
  for (const BasePose& p : poses) {
    if (out.size() >= count) break;
    bool ok = true;
    for (const BasePose& o : out) ok = ok && separated(p.p, o.p, dist_m, yaw_rad);
    if (ok) out.push_back(p);
  }
  return out;
}

// The grid is scored on the base links alone; its best distinct poses are then ranked, and refined
// by hill climbing, with the first joint's links at their best angle added (a round base on a round
// pedestal is told apart by the shoulder it carries).
std::vector<BasePose> searchBase(const PoseScore& base_only, const PoseScore& with_first, std::size_t first_cost,
                                 const Eigen::Isometry3d& T_rough, const CoarseSearchParams& prm,
                                 std::size_t& evaluations) {
  const double step = prm.base_xy_step_m, ystep = prm.base_yaw_step_deg * kDeg;
  const int nxy = int(std::floor(prm.base_xy_range_m / step + 1e-9));
  const int nz = int(std::floor(prm.base_z_range_m / step + 1e-9));
  const int nyaw = int(std::floor(prm.base_yaw_range_deg * kDeg / ystep + 1e-9));
  std::vector<BasePose> grid;
  for (int iy = -nyaw; iy <= nyaw; ++iy)
    for (int iz = -nz; iz <= nz; ++iz)
      for (int ly = -nxy; ly <= nxy; ++ly)
        for (int lx = -nxy; lx <= nxy; ++lx) {
          BasePose b;
          b.p = Eigen::Vector4d(lx * step, ly * step, iz * step, iy * ystep);
          grid.push_back(b);
        }
  scoreBases(grid, base_only, T_rough);
  evaluations += grid.size();
  std::vector<BasePose> seeds = distinctBest(grid, 20, 2.0 * step, 2.0 * ystep);
  // A base that says little on its own (a flat disc on a table) gets seeds from a translation grid
  // at the rough yaw scored with the first joint's links too (their best angle absorbs the yaw).
  if (first_cost > 1) {
    std::vector<BasePose> shifts;
    for (int iz = -nz; iz <= nz; ++iz)
      for (int ly = -nxy; ly <= nxy; ++ly)
        for (int lx = -nxy; lx <= nxy; ++lx) {
          BasePose b;
          b.p = Eigen::Vector4d(lx * step, ly * step, iz * step, 0.0);
          shifts.push_back(b);
        }
    scoreBases(shifts, with_first, T_rough);
    evaluations += shifts.size() * first_cost;
    std::vector<BasePose> more = distinctBest(shifts, 20, 2.0 * step, 2.0 * ystep);
    // Each shift at the rough yaw, then turned through the whole yaw range: the base's own shape
    // decides the yaw that the first joint would otherwise absorb.
    for (BasePose& m : more) {
      std::vector<BasePose> turns;
      for (int iy = -nyaw; iy <= nyaw; ++iy) {
        BasePose b = m;
        b.p[3] = iy * ystep;
        turns.push_back(b);
      }
      scoreBases(turns, with_first, T_rough);
      evaluations += turns.size() * first_cost;
      m = *std::min_element(turns.begin(), turns.end(),
                            [](const BasePose& a, const BasePose& b) { return a.score < b.score; });
    }
    scoreBases(seeds, with_first, T_rough);
    evaluations += seeds.size() * first_cost;
    seeds.insert(seeds.end(), more.begin(), more.end());
  }
  const std::size_t handed = std::size_t(std::max(1, prm.base_candidates));
  seeds = distinctBest(seeds, handed, 2.0 * step, 2.0 * ystep);
  // Hill climbing on the 80 neighbours at half, then a quarter of the grid step, within the search
  // box: a base that looks alike turned by a quarter turn (a square foot) would otherwise climb out
  // of the box to the turned look-alike, with the first joint turned back by as much.
  const Eigen::Vector4d box(prm.base_xy_range_m, prm.base_xy_range_m, prm.base_z_range_m, prm.base_yaw_range_deg * kDeg);
  for (BasePose& s : seeds) {
    for (double f : {0.5, 0.25}) {
      const Eigen::Vector4d h(step * f, step * f, step * f, ystep * f);
      for (int round = 0; round < 20; ++round) {
        std::vector<BasePose> around;
        for (int c = 0; c < 81; ++c) {
          if (c == 40) continue;  // the centre itself
          Eigen::Vector4d d;
          int k = c;
          for (int a = 0; a < 4; ++a, k /= 3) d[a] = double(k % 3 - 1) * h[a];
          BasePose b;
          b.p = s.p + d;
          if ((b.p.cwiseAbs() - box).maxCoeff() > 1e-12) continue;
          around.push_back(b);
        }
        if (around.empty()) break;
        scoreBases(around, with_first, T_rough);
        evaluations += around.size() * first_cost;
        const auto best = std::min_element(around.begin(), around.end(),
                                           [](const BasePose& a, const BasePose& b) { return a.score < b.score; });
        if (!(best->score < s.score)) break;
        s = *best;
      }
    }
  }
  return distinctBest(seeds, handed, 0.05, 5.0 * kDeg);
}

struct Beam {
  Eigen::Isometry3d T_base;
  Eigen::VectorXd q;
  std::vector<double> scores;
  double total = 0.0;  // sum of the scored groups
  double rank = 0.0;   // total plus the lookahead of the next joint
  std::vector<double> margins;  // per searched joint: second-best minimum minus best (ranked score)
};

// Candidate values of joint qi: the whole range (or a window around the guess) at the sweep step.
std::vector<double> jointSweep(const Joint& j, const std::optional<double>& guess, const CoarseSearchParams& prm,
                               bool& circular) {
  const bool prismatic = j.type == JointType::kPrismatic;
  const double step = prismatic ? prm.joint_step_m : prm.joint_step_deg * kDeg;
  double lo = j.limits.lower, hi = j.limits.upper;
  circular = false;
  if (j.type == JointType::kContinuous || !(std::isfinite(lo) && std::isfinite(hi)) || hi - lo >= 2.0 * M_PI - 1e-9) {
    if (!prismatic) {
      lo = std::isfinite(lo) ? lo : -M_PI;
      hi = lo + 2.0 * M_PI;
      circular = true;
    }
  }
  if (guess) {
    const double w = prismatic ? prm.guess_window_m : prm.guess_window_deg * kDeg;
    if (!circular) {
      lo = std::max(lo, *guess - w);
      hi = std::min(hi, *guess + w);
    } else {
      lo = *guess - w;
      hi = *guess + w;
    }
    circular = false;
  }
  std::vector<double> out;
  const int n = std::max(1, int(std::floor((hi - lo) / step + 1e-9)) + (circular ? 0 : 1));
  for (int i = 0; i < n; ++i) out.push_back(lo + step * i);
  if (!circular && out.back() < hi - 1e-12) out.push_back(hi);
  return out;
}

// The coarser sweep of joint qi + 1 that the lookahead scores each angle of joint qi with (empty
// when qi is the last joint or the lookahead is off).
std::vector<double> lookaheadSweep(const RobotModel& robot, int qi, const std::optional<Eigen::VectorXd>& q_guess,
                                   const CoarseSearchParams& prm) {
  if (qi + 1 >= robot.dof() || prm.lookahead_step_deg <= 0.0) return {};
  CoarseSearchParams lp = prm;
  lp.joint_step_deg = prm.lookahead_step_deg;
  lp.joint_step_m = prm.joint_step_m * prm.lookahead_step_deg / prm.joint_step_deg;
  bool circular = false;
  return jointSweep(robot.joints[std::size_t(robot.actuated_joints[std::size_t(qi + 1)])],
                    q_guess ? std::optional<double>((*q_guess)[qi + 1]) : std::nullopt, lp, circular);
}

}  // namespace

CoarseSearchResult coarseChainSearch(const RobotModel& robot, const LinkSurfaceSamples& samples,
                                     const ScanDistanceField& field, const std::vector<Eigen::Vector3d>& stations,
                                     const Eigen::Isometry3d& T_world_base_rough,
                                     const std::optional<Eigen::VectorXd>& q_guess, const CoarseSearchParams& prm,
                                     const StationOcclusion* occlusion) {
  if (samples.links.size() != robot.links.size())
    throw InternalError("coarseChainSearch: samples do not belong to this robot");
  if (q_guess && q_guess->size() != robot.dof()) throw InternalError("coarseChainSearch: guess size != dof");
  if (!(prm.base_xy_step_m > 0) || !(prm.base_yaw_step_deg > 0) || !(prm.joint_step_deg > 0) ||
      !(prm.joint_step_m > 0) || !(prm.truncation_m > 0) || prm.beam_width < 1 || prm.minima_per_joint < 1)
    throw InternalError("coarseChainSearch: steps, truncation, beam and minima must be positive");
  const fit::ChainGroups groups = fit::chainGroups(robot);
  const Scorer score{samples, field, stations, prm.truncation_m, occlusion, prm.occluded_cost};
  CoarseSearchResult result;

  Eigen::VectorXd q0 = q_guess ? *q_guess : Eigen::VectorXd::Zero(robot.dof());
  fit::clampToLimits(robot, q0);
  std::vector<Beam> beams;
  // The base search scores without the occlusion test: the base stands on the floor or a pedestal,
  // so every pose of the search box that sinks it into scanned surface would read as "occluded"
  // and cheap; its own returns are what fixes it (it is rarely hidden behind the arm).
  const Scorer base_score{samples, field, stations, prm.truncation_m, nullptr, prm.occluded_cost};
  const PoseScore base_only = [&](const Eigen::Isometry3d& T) {
    return base_score(groups.groups[0], forwardKinematics(robot, T, q0));
  };
  std::vector<double> first_sweep;
  if (robot.dof() > 0 && prm.lookahead_step_deg > 0.0) {
    CoarseSearchParams lp = prm;
    lp.joint_step_deg = prm.lookahead_step_deg;
    lp.joint_step_m = prm.joint_step_m * prm.lookahead_step_deg / prm.joint_step_deg;
    bool circular = false;
    first_sweep = jointSweep(robot.joints[std::size_t(robot.actuated_joints[0])],
                             q_guess ? std::optional<double>((*q_guess)[0]) : std::nullopt, lp, circular);
  }
  const PoseScore with_first = [&](const Eigen::Isometry3d& T) {
    double best = first_sweep.empty() ? 0.0 : 1e300;
    Eigen::VectorXd q = q0;
    for (double v : first_sweep) {
      q[0] = v;
      best = std::min(best, base_score(groups.groups[1], forwardKinematics(robot, T, q), std::max(1, prm.lookahead_sample_stride)));
    }
    return base_only(T) + best;
  };
  for (const BasePose& b : searchBase(base_only, with_first, 1 + first_sweep.size(), T_world_base_rough, prm,
                                      result.evaluations))
    beams.push_back({basePose(T_world_base_rough, b.p), q0, {b.score}, b.score, b.score, {}});

  for (int qi = 0; qi < robot.dof(); ++qi) {
    const Joint& joint = robot.joints[std::size_t(robot.actuated_joints[std::size_t(qi)])];
    const std::vector<int>& links = groups.groups[std::size_t(1 + qi)];
    bool circular = false;
    const std::vector<double> sweep =
        jointSweep(joint, q_guess ? std::optional<double>((*q_guess)[qi]) : std::nullopt, prm, circular);
    const double step = joint.type == JointType::kPrismatic ? prm.joint_step_m : prm.joint_step_deg * kDeg;
    const double separation = joint.type == JointType::kPrismatic ? 4.0 * prm.joint_step_m : prm.minima_separation_deg * kDeg;
    // Lookahead (beyond the paper's strictly sequential order): each angle of this joint is scored
    // with its own links plus the best placement of the next joint's links over a coarser sweep, so a
    // link that is round about its axis (a forearm roll) is decided by what it carries.
    const bool lookahead = qi + 1 < robot.dof() && prm.lookahead_step_deg > 0.0;
    const std::vector<double> inner = lookaheadSweep(robot, qi, q_guess, prm);
    const std::vector<int>* next_links = lookahead ? &groups.groups[std::size_t(2 + qi)] : nullptr;
    const int stride = std::max(1, prm.lookahead_sample_stride);
    std::vector<Beam> next;
    bool any_flat = false;
    for (const Beam& beam : beams) {
      std::vector<double> curve(sweep.size()), ahead(sweep.size(), 0.0);
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, sweep.size(), 4), [&](const tbb::blocked_range<std::size_t>& r) {
        for (std::size_t i = r.begin(); i != r.end(); ++i) {
          Eigen::VectorXd q = beam.q;
          q[qi] = sweep[i];
          curve[i] = score(links, forwardKinematics(robot, beam.T_base, q));
          if (!lookahead) continue;
          double best = 1e300;
          for (double v : inner) {
            q[qi + 1] = v;
            best = std::min(best, score(*next_links, forwardKinematics(robot, beam.T_base, q), stride));
          }
          ahead[i] = best;
        }
      });
      result.evaluations += sweep.size() * (1 + inner.size());
      std::vector<double> ranked(sweep.size());
      for (std::size_t i = 0; i < sweep.size(); ++i) ranked[i] = curve[i] + ahead[i];
      bool flat = false;
      const std::vector<std::size_t> picks = fit::pickAngles(ranked, circular, std::max(2, prm.minima_per_joint),
                                                        int(std::lround(separation / step)), prm.flat_score_range, flat);
      double margin = 1.0;
      if (flat) {
        margin = 0.0;
      } else if (!picks.empty()) {
        const std::size_t other = fit::otherBasin(ranked, circular, picks[0], int(std::lround(separation / step)),
                                             prm.basin_barrier_fraction);
        if (other != std::size_t(-1)) margin = ranked[other] - ranked[picks[0]];
      }
      for (std::size_t k = 0; k < picks.size() && (flat || int(k) < prm.minima_per_joint); ++k) {
        const std::size_t i = picks[k];
        Beam b = beam;
        b.margins.push_back(margin);
        b.q[qi] = sweep[i];
        fit::clampToLimits(robot, b.q);
        b.scores.push_back(curve[i]);
        b.total += curve[i];
        b.rank = b.total + ahead[i];
        next.push_back(std::move(b));
      }
      any_flat = any_flat || flat;
    }
    if (any_flat) result.flat_joints.push_back(qi);
    std::stable_sort(next.begin(), next.end(), [](const Beam& a, const Beam& b) { return a.rank < b.rank; });
    // A flat joint keeps all of its evenly spaced angles for the next joint to decide between.
    const std::size_t keep = std::size_t(any_flat ? std::max(prm.beam_width, 24) : prm.beam_width);
    if (next.size() > keep) next.resize(keep);
    beams = std::move(next);
  }
  for (const Beam& b : beams) result.candidates.push_back({b.T_base, b.q, b.total, b.scores, b.margins});
  return result;
}

double resweepJoint(const RobotModel& robot, const LinkSurfaceSamples& samples, const ScanDistanceField& field,
                    const std::vector<Eigen::Vector3d>& stations, const Eigen::Isometry3d& T_world_base,
                    const Eigen::VectorXd& q, int qi, const std::optional<Eigen::VectorXd>& q_guess,
                    const CoarseSearchParams& prm, const StationOcclusion* occlusion, double* margin) {
  if (qi < 0 || qi >= robot.dof() || q.size() != robot.dof() || samples.links.size() != robot.links.size())
    throw InternalError("resweepJoint: joint index or sizes do not match the robot");
  const fit::ChainGroups groups = fit::chainGroups(robot);
  const Scorer score{samples, field, stations, prm.truncation_m, occlusion, prm.occluded_cost};
  const Joint& joint = robot.joints[std::size_t(robot.actuated_joints[std::size_t(qi)])];
  bool circular = false;
  std::vector<double> sweep = jointSweep(joint, q_guess ? std::optional<double>((*q_guess)[qi]) : std::nullopt, prm, circular);
  sweep.insert(sweep.begin(), q[qi]);  // the current angle first: it wins ties
  const bool lookahead = qi + 1 < robot.dof() && prm.lookahead_step_deg > 0.0;
  std::vector<double> inner = lookaheadSweep(robot, qi, q_guess, prm);
  if (lookahead) inner.push_back(q[qi + 1]);
  const std::vector<int>& links = groups.groups[std::size_t(1 + qi)];
  std::vector<double> ranked(sweep.size(), 0.0);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, sweep.size(), 4), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t i = r.begin(); i != r.end(); ++i) {
      Eigen::VectorXd qq = q;
      qq[qi] = sweep[i];
      fit::clampToLimits(robot, qq);
      double v = score(links, forwardKinematics(robot, T_world_base, qq));
      if (lookahead) {
        double best = 1e300;
        for (double a : inner) {
          qq[qi + 1] = a;
          fit::clampToLimits(robot, qq);
          best = std::min(best, score(groups.groups[std::size_t(2 + qi)], forwardKinematics(robot, T_world_base, qq),
                                      std::max(1, prm.lookahead_sample_stride)));
        }
        v += best;
      }
      ranked[i] = v;
    }
  });
  std::size_t best = 0;
  for (std::size_t i = 1; i < sweep.size(); ++i)
    if (ranked[i] < ranked[best]) best = i;
  if (margin) {
    // Over the regular sweep (without the current angle, which is off the grid).
    const std::vector<double> curve(ranked.begin() + 1, ranked.end());
    const double step = joint.type == JointType::kPrismatic ? prm.joint_step_m : prm.joint_step_deg * kDeg;
    const double separation = joint.type == JointType::kPrismatic ? 4.0 * prm.joint_step_m : prm.minima_separation_deg * kDeg;
    bool flat = false;
    const std::vector<std::size_t> picks =
        fit::pickAngles(curve, circular, 1, int(std::lround(separation / step)), prm.flat_score_range, flat);
    const std::size_t other = picks.empty() ? std::size_t(-1)
                                            : fit::otherBasin(curve, circular, picks[0], int(std::lround(separation / step)),
                                                         prm.basin_barrier_fraction);
    *margin = flat ? 0.0 : other != std::size_t(-1) ? curve[other] - std::min(curve[picks[0]], ranked[0]) : 1.0;
  }
  Eigen::VectorXd out = q;
  out[qi] = sweep[best];
  fit::clampToLimits(robot, out);
  return out[qi];
}

}  // namespace twin
