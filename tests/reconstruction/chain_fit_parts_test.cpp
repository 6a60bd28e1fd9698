// The building blocks of the articulated fit against independent oracles: the residual rows of the
// posed chain against central differences through forwardKinematics, the distance field against
// brute force over the occupied voxels, voxel thinning against a direct count, the k-d tree against
// a linear scan, scan normals against a tilted plane, a sphere and a line, the station occlusion map against a plane seen from a known station, the other
// basin of a score curve against a flood fill, whole turns of a multi-turn joint against trying
// every turn.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <algorithm>
#include <random>
#include <set>

#include "reconstruction/internal/chain_model.h"
#include "reconstruction/internal/scan_normals.h"
#include "reconstruction/internal/score_curve_minima.h"
#include "reconstruction/point_kd_tree.h"
#include "reconstruction/scan_distance_field.h"
#include "reconstruction/station_occlusion.h"
#include "reconstruction/voxel_subsample.h"
#include "test_paths.h"
#include "twin/core/kinematics.h"
#include "twin/core/robot_loader.h"

namespace twin {
namespace {

TEST(ChainModel, NormalRowsMatchFiniteDifferencesOfForwardKinematics) {
  const RobotModel robot = loadRobotModel(test::sourceDir() / "assets/robots/ht_r6/ht_r6.urdf");
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const fit::ChainGroups groups = fit::chainGroups(robot);
  ASSERT_EQ(groups.groups.size(), std::size_t(robot.dof()) + 1);
  for (int trial = 0; trial < 5; ++trial) {
    Eigen::VectorXd q(robot.dof());
    for (int i = 0; i < robot.dof(); ++i) q[i] = 0.8 * u(rng);
    const Eigen::Isometry3d T_base = Eigen::Translation3d(u(rng), u(rng), 0.1 * u(rng)) *
                                     Eigen::AngleAxisd(u(rng), Eigen::Vector3d(u(rng), u(rng), 1).normalized());
    const fit::PosedChain chain = fit::poseChain(robot, T_base, q);
    for (std::size_t link = 0; link < robot.links.size(); ++link) {
      const Eigen::Vector3d p_link(u(rng), u(rng), u(rng));
      const Eigen::Vector3d n = Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized();
      const Eigen::Vector3d x = chain.T_world_links[link] * p_link;
      Eigen::RowVectorXd row = Eigen::RowVectorXd::Zero(6 + robot.dof());
      fit::addNormalRow(chain, int(link), x, n, row);
      const double h = 1e-6;
      for (int c = 0; c < 6 + robot.dof(); ++c) {
        Eigen::Isometry3d Tp = T_base, Tm = T_base;
        Eigen::VectorXd qp = q, qm = q;
        if (c < 6) {
          Eigen::Matrix<double, 6, 1> d = Eigen::Matrix<double, 6, 1>::Zero();
          d[c] = h;
          Tp = fit::applyBaseTwist(T_base, d);
          Tm = fit::applyBaseTwist(T_base, -d);
        } else {
          qp[c - 6] += h;
          qm[c - 6] -= h;
        }
        const double fp = n.dot(forwardKinematics(robot, Tp, qp)[link] * p_link);
        const double fm = n.dot(forwardKinematics(robot, Tm, qm)[link] * p_link);
        EXPECT_NEAR(row[c], (fp - fm) / (2 * h), 1e-6) << "link " << link << " column " << c;
      }
      // The link's group is the nearest moving joint above it: moving any other joint's group
      // alone never moves it.
      const int g = groups.link_group[link];
      for (int j = 0; j < robot.dof(); ++j)
        if (g != 0 && j > g - 1) {
          EXPECT_EQ(row[6 + j], 0.0) << "link " << link << " joint " << j;
        }
    }
  }
}

// The demo robot's wrist rolls (a4, a6) turn +-350 deg: 35 and -325 deg pose the links alike. The
// turns chosen equal the nearest of q + k turns (k = -3..3) inside the limits, and the links stand
// where they stood.
TEST(ChainModel, NearestTurnsKeepThePoseAndComeNearestTheReference) {
  const RobotModel robot = loadRobotModel(test::sourceDir() / "assets/robots/ht_r6/ht_r6.urdf");
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int moved = 0;
  for (int trial = 0; trial < 200; ++trial) {
    Eigen::VectorXd q(robot.dof()), ref(robot.dof());
    for (int i = 0; i < robot.dof(); ++i) {
      const Joint& j = robot.joints[std::size_t(robot.actuated_joints[std::size_t(i)])];
      q[i] = j.limits.lower + u(rng) * (j.limits.upper - j.limits.lower);
      ref[i] = trial % 2 ? 0.0 : j.limits.lower + u(rng) * (j.limits.upper - j.limits.lower);
    }
    Eigen::VectorXd turned = q;
    fit::nearestTurns(robot, ref, turned);
    const auto before = forwardKinematics(robot, Eigen::Isometry3d::Identity(), q);
    const auto after = forwardKinematics(robot, Eigen::Isometry3d::Identity(), turned);
    for (std::size_t l = 0; l < before.size(); ++l) {
      EXPECT_TRUE(before[l].isApprox(after[l], 1e-9)) << l;
    }
    for (int i = 0; i < robot.dof(); ++i) {
      const Joint& j = robot.joints[std::size_t(robot.actuated_joints[std::size_t(i)])];
      double best = q[i];
      for (int k = -3; k <= 3; ++k) {
        const double c = q[i] + 2.0 * M_PI * k;
        if (c >= j.limits.lower && c <= j.limits.upper && std::abs(c - ref[i]) < std::abs(best - ref[i])) best = c;
      }
      EXPECT_NEAR(turned[i], best, 1e-9) << "trial " << trial << " joint " << i;
      moved += std::abs(turned[i] - q[i]) > 1.0 ? 1 : 0;
    }
  }
  EXPECT_GT(moved, 50);  // the wrist rolls were turned often: the check above compared real moves
}

// Normals against the analytic ones: a tilted plane and a sphere sampled at 1 cm with 1 mm of
// noise, and a line, which spans no surface.
TEST(ScanNormals, PlaneAndSphereGiveTheirAnalyticNormalsALineNone) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> noise(0.0, 0.001);
  std::vector<Eigen::Vector3d> pts;
  const Eigen::Vector3d plane_n = Eigen::Vector3d(-0.3, 0.2, 1.0).normalized();
  for (int i = 0; i < 30; ++i)
    for (int j = 0; j < 30; ++j) {
      const double x = 0.01 * i, y = 0.01 * j;
      pts.emplace_back(x, y, 0.3 * x - 0.2 * y + noise(rng));
    }
  const std::size_t sphere_from = pts.size();
  const Eigen::Vector3d centre(2.0, 0.0, 0.0);
  const double radius = 0.2;
  const int m = 2000;  // a Fibonacci lattice: even spacing (about 1 cm), no crowded poles
  for (int k = 0; k < m; ++k) {
    const double z = 1.0 - (2.0 * k + 1.0) / m, ph = k * M_PI * (3.0 - std::sqrt(5.0));
    const Eigen::Vector3d u(std::sqrt(1.0 - z * z) * std::cos(ph), std::sqrt(1.0 - z * z) * std::sin(ph), z);
    pts.push_back(centre + (radius + noise(rng)) * u);
  }
  const std::size_t line_from = pts.size();
  for (int i = 0; i < 40; ++i) pts.emplace_back(-2.0 + 0.01 * i, 1.0, 1.0);
  const std::vector<Eigen::Vector3d> n = fit::scanNormals(pts);
  ASSERT_EQ(n.size(), pts.size());
  const double tol = std::cos(10.0 * M_PI / 180.0);
  for (std::size_t i = 0; i < sphere_from; ++i) EXPECT_GT(std::abs(n[i].dot(plane_n)), tol) << i;
  for (std::size_t i = sphere_from; i < line_from; ++i) {
    EXPECT_GT(std::abs(n[i].dot((pts[i] - centre).normalized())), tol) << i;
  }
  for (std::size_t i = line_from; i < pts.size(); ++i) EXPECT_TRUE(n[i].isZero()) << i;
}

TEST(ScanDistanceField, EqualsBruteForceAtVoxelCentres) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  std::vector<Eigen::Vector3f> pts;
  for (int i = 0; i < 60; ++i) pts.emplace_back(u(rng), u(rng), 0.5f * u(rng));
  DistanceFieldParams p;
  p.voxel_m = 0.05;
  p.truncation_m = 0.3;
  const Eigen::AlignedBox3d box(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 1, 0.5));
  const ScanDistanceField field(pts, box, p);
  // Oracle: the occupied voxel centres, and the exact distance between centres.
  std::vector<Eigen::Vector3d> occupied;
  for (const auto& q : pts) occupied.push_back((q.cast<double>() / p.voxel_m).array().round().matrix() * p.voxel_m);
  const Eigen::Vector3i d = field.dims();
  for (int z = 0; z < d.z(); ++z)
    for (int y = 0; y < d.y(); ++y)
      for (int x = 0; x < d.x(); ++x) {
        const Eigen::Vector3d c = Eigen::Vector3d(x, y, z) * p.voxel_m;
        double best = 1e9;
        for (const auto& o : occupied) best = std::min(best, (o - c).norm());
        ASSERT_NEAR(field.distance(c), std::min(best, p.truncation_m), 1e-5) << x << " " << y << " " << z;
      }
  EXPECT_DOUBLE_EQ(field.distance(Eigen::Vector3d(5, 5, 5)), p.truncation_m);
}

TEST(ScanDistanceField, BetweenCentresIsTheTrilinearBlendOfTheCornerValues) {
  // Off the voxel centres, inside the grid (the fast path) and in its last cells (the bounds-checked
  // path), against a blend computed here from the centre values (checked against brute force above).
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  std::vector<Eigen::Vector3f> pts;
  for (int i = 0; i < 40; ++i) pts.emplace_back(u(rng), u(rng), 0.5f * u(rng));
  DistanceFieldParams p;
  p.voxel_m = 0.05;
  p.truncation_m = 0.3;
  const ScanDistanceField field(pts, Eigen::AlignedBox3d(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 1, 0.5)), p);
  const Eigen::Vector3i d = field.dims();
  const auto centre = [&](int x, int y, int z) {
    if (x < 0 || y < 0 || z < 0 || x >= d.x() || y >= d.y() || z >= d.z()) return p.truncation_m;
    return field.distance(Eigen::Vector3d(x, y, z) * p.voxel_m);
  };
  std::uniform_real_distribution<double> w(-0.9, 1.0);
  for (int i = 0; i < 2000; ++i) {
    const Eigen::Vector3d g(w(rng) * d.x(), w(rng) * d.y(), w(rng) * d.z());
    if ((g.array() < 0.0).any()) continue;
    const Eigen::Vector3d f = g.array().floor();
    const Eigen::Vector3d t = g - f;
    const int x = int(f.x()), y = int(f.y()), z = int(f.z());
    double expected = 0.0;
    for (int c = 0; c < 8; ++c) {
      const int dx = c & 1, dy = (c >> 1) & 1, dz = (c >> 2) & 1;
      expected += (dx ? t.x() : 1 - t.x()) * (dy ? t.y() : 1 - t.y()) * (dz ? t.z() : 1 - t.z()) *
                  centre(x + dx, y + dy, z + dz);
    }
    if (x >= d.x() || y >= d.y() || z >= d.z()) expected = p.truncation_m;
    ASSERT_NEAR(field.distance(g * p.voxel_m), expected, 1e-6) << g.transpose();
  }
}

TEST(StationOcclusion, APlaneHidesWhatIsBehindItFromItsStationOnly) {
  // Station 0 at the origin looking along +x, station 1 behind the plane looking back; a square of
  // returns on the plane x = 2 seen only by station 0.
  std::vector<Eigen::Isometry3d> poses(2, Eigen::Isometry3d::Identity());
  poses[1].translation() = Eigen::Vector3d(5, 0, 0);
  std::vector<Eigen::Vector3f> pts;
  std::vector<std::int32_t> station;
  for (int i = -50; i <= 50; ++i)
    for (int j = -50; j <= 50; ++j) {
      pts.emplace_back(2.0f, 0.004f * float(i), 0.004f * float(j));
      station.push_back(0);
    }
  StationOcclusionParams prm;
  prm.margin_m = 0.03;
  const StationOcclusion occ(pts, station, poses, prm);
  ASSERT_EQ(occ.stations(), 2u);
  EXPECT_TRUE(occ.occluded(0, Eigen::Vector3d(3.0, 0.05, -0.05)));    // behind the plane
  EXPECT_TRUE(occ.occluded(0, Eigen::Vector3d(2.05, 0.0, 0.1)));     // beyond the margin
  EXPECT_FALSE(occ.occluded(0, Eigen::Vector3d(2.02, 0.0, 0.1)));    // on it, within the margin
  EXPECT_FALSE(occ.occluded(0, Eigen::Vector3d(1.0, 0.05, 0.0)));    // in front of it
  EXPECT_FALSE(occ.occluded(0, Eigen::Vector3d(3.0, 2.0, 0.0)));     // another direction: nothing measured
  EXPECT_FALSE(occ.occluded(0, Eigen::Vector3d(-3.0, 0.0, 0.0)));    // the opposite face of the cube map
  EXPECT_FALSE(occ.occluded(1, Eigen::Vector3d(3.0, 0.0, 0.0)));     // station 1 measured nothing
  EXPECT_FALSE(occ.occluded(7, Eigen::Vector3d(3.0, 0.0, 0.0)));     // no such station
}

TEST(VoxelSubsample, KeepsTheLowestIndexOfEveryOccupiedVoxel) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<float> u(-0.5f, 0.5f);
  std::vector<Eigen::Vector3f> pts;
  for (int i = 0; i < 5000; ++i) pts.emplace_back(u(rng), u(rng), u(rng));
  pts.emplace_back(NAN, 0.f, 0.f);
  const std::vector<std::size_t> kept = voxelSubsample(pts, 0.1);
  std::set<std::tuple<long, long, long>> seen;
  std::vector<std::size_t> expected;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (!pts[i].allFinite()) continue;
    const auto key = std::make_tuple(long(std::floor(pts[i].x() / 0.1)), long(std::floor(pts[i].y() / 0.1)),
                                     long(std::floor(pts[i].z() / 0.1)));
    if (seen.insert(key).second) expected.push_back(i);
  }
  EXPECT_EQ(kept, expected);
}

TEST(PointKdTree, NearestEqualsLinearScan) {
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < 3000; ++i) pts.emplace_back(u(rng), u(rng), u(rng));
  const PointKdTree tree(pts);
  for (int k = 0; k < 500; ++k) {
    const Eigen::Vector3d q(1.3 * u(rng), 1.3 * u(rng), 1.3 * u(rng));
    double best = 1e9;
    for (const auto& p : pts) best = std::min(best, (p - q).norm());
    const PointNearest n = tree.nearest(q);
    ASSERT_GE(n.index, 0);
    EXPECT_NEAR(n.distance, best, 1e-12);
    const PointNearest limited = tree.nearest(q, 0.5 * best);
    EXPECT_EQ(limited.index, -1);
  }
}

// Oracle for otherBasin: m lies in another basin than `best` when the samples below s[m] + rise
// that a flood fill reaches from `best` (stepping to neighbours, round the end when circular) do
// not include m; of those minima far enough away, the lowest (the first on ties).
std::size_t otherBasinByFloodFill(const std::vector<double>& s, bool circular, std::size_t best, int separation,
                                  double fraction) {
  const std::size_t n = s.size();
  std::vector<double> sorted = s;
  std::sort(sorted.begin(), sorted.end());
  const double rise = fraction * std::max(0.0, sorted[n / 2] - s[best]);
  std::size_t out = std::size_t(-1);
  for (std::size_t m = 0; m < n; ++m) {
    const double l = circular || m > 0 ? s[(m + n - 1) % n] : 1e300, r = circular || m + 1 < n ? s[(m + 1) % n] : 1e300;
    if (!(s[m] <= l && s[m] <= r)) continue;
    const std::size_t d = circular ? std::min(m > best ? m - best : best - m, n - (m > best ? m - best : best - m))
                                   : (m > best ? m - best : best - m);
    if (int(d) < separation) continue;
    std::vector<char> seen(n, 0);
    std::vector<std::size_t> todo{best};
    seen[best] = 1;
    while (!todo.empty()) {
      const std::size_t i = todo.back();
      todo.pop_back();
      for (const long step : {-1L, 1L}) {
        const long j = long(i) + step;
        if (!circular && (j < 0 || j >= long(n))) continue;
        const std::size_t k = std::size_t((j + long(n)) % long(n));
        if (!seen[k] && s[k] < s[m] + rise) {
          seen[k] = 1;
          todo.push_back(k);
        }
      }
    }
    if (seen[m]) continue;
    if (out == std::size_t(-1) || s[m] < s[out]) out = m;
  }
  return out;
}

std::vector<double> basinCurve(std::size_t n, const std::vector<std::array<double, 3>>& dips, double ripple) {
  std::vector<double> s(n, 1.0);
  for (std::size_t i = 0; i < n; ++i) {
    for (const auto& [centre, depth, width] : dips) s[i] -= depth * std::exp(-std::pow((double(i) - centre) / width, 2));
    s[i] += ripple * std::cos(2.0 * M_PI * double(i) / 4.0);
  }
  return s;
}

std::size_t lowest(const std::vector<double>& s) { return std::size_t(std::min_element(s.begin(), s.end()) - s.begin()); }

// The forearm roll of the FANUC M-10iA: one broad basin whose floor ripples (minima 4 steps apart,
// 8 degrees at 2-degree steps) is one answer; a second dip behind a barrier is another basin.
TEST(ScoreCurveMinima, RippleOnOneBasinFloorIsNoOtherBasinASecondDipIs) {
  const std::vector<double> one = basinCurve(180, {{90.0, 0.8, 30.0}}, 0.01);
  EXPECT_EQ(fit::otherBasin(one, true, lowest(one), 4, 0.1), std::size_t(-1));
  const std::vector<double> two = basinCurve(180, {{90.0, 0.8, 30.0}, {20.0, 0.7, 5.0}}, 0.01);
  const std::size_t other = fit::otherBasin(two, true, lowest(two), 4, 0.1);
  ASSERT_NE(other, std::size_t(-1));
  EXPECT_NEAR(double(other), 20.0, 2.0);
  // Without the barrier test every ripple minimum 8 degrees away would be the "second basin".
  bool flat = false;
  const std::vector<std::size_t> picks = fit::pickAngles(one, true, 2, 4, 0.01, flat);
  ASSERT_EQ(picks.size(), 2u);
  EXPECT_LT(one[picks[1]] - one[picks[0]], 0.03);
}

// Two dips joined across the ends of the sweep: one basin when the sweep is a full turn, two when
// it is a range with ends.
TEST(ScoreCurveMinima, TheWayRoundTheEndsCountsOnlyOnACircularSweep) {
  const std::vector<double> s = basinCurve(120, {{2.0, 0.8, 10.0}, {118.0, 0.75, 10.0}}, 0.0);
  EXPECT_EQ(fit::otherBasin(s, true, lowest(s), 4, 0.1), std::size_t(-1));
  const std::size_t other = fit::otherBasin(s, false, lowest(s), 4, 0.1);
  ASSERT_NE(other, std::size_t(-1));
  EXPECT_GE(other, 110u);
}

TEST(ScoreCurveMinima, OtherBasinEqualsAFloodFillOnRandomCurves) {
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int found = 0, none = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const std::size_t n = 20 + std::size_t(u(rng) * 200);
    std::vector<std::array<double, 3>> dips;
    for (int k = 0, m = 1 + int(u(rng) * 4); k < m; ++k) dips.push_back({u(rng) * double(n), u(rng), 1.0 + 8.0 * u(rng)});
    std::vector<double> s = basinCurve(n, dips, 0.0);
    for (double& v : s) v += 0.03 * u(rng);
    const bool circular = trial % 2 == 0;
    const int separation = 1 + int(u(rng) * 6);
    const double fraction = 0.3 * u(rng);
    const std::size_t best = lowest(s);
    const std::size_t want = otherBasinByFloodFill(s, circular, best, separation, fraction);
    EXPECT_EQ(fit::otherBasin(s, circular, best, separation, fraction), want) << "trial " << trial;
    (want == std::size_t(-1) ? none : found)++;
  }
  // Both answers occur, so the comparison means something.
  EXPECT_GT(found, 50);
  EXPECT_GT(none, 20);
}

}  // namespace
}  // namespace twin
