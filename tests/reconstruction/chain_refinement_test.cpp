// The refinement's scan cull (chain_refinement.cpp, ScanCull) against an exhaustive search: from a
// start several centimetres and degrees off, so that the links travel beyond the cull's first reach
// and it is rebuilt, every point it leaves out at every iteration is searched against every active
// link surface and must lie beyond the trim (RefinementParams::verify_scan_cull), in the joint
// refinement (everything free) and in a sequential stage (one joint, its link alone), with a floor
// and clutter round the robot. A cull that reaches too short is caught by the same search.
//
// Trajectories are not compared: the refinement is not smooth in its start (points cross the trim
// and trade triangles at edges), so a start moved by 1e-14 rad ends 2e-4 rad apart after two steps,
// and a cull that only reorders the sums does as much.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "twin/core/error.h"

#include "reconstruction/chain_refinement.h"
#include "reconstruction/link_surface_samples.h"
#include "test_paths.h"
#include "twin/core/kinematics.h"
#include "twin/core/robot_loader.h"

namespace twin {
namespace {

constexpr double kDeg = M_PI / 180.0;

struct Scene {
  RobotModel robot;
  LinkSurfaceSamples samples;
  FitScan scan;
  Eigen::Isometry3d T_truth = Eigen::Isometry3d::Identity();
  Eigen::VectorXd q_truth;
};

Scene makeScene() {
  Scene s;
  s.robot = loadRobotModel(test::sourceDir() / "assets/robots/ht_r6/ht_r6.urdf");
  LinkSurfaceSampleParams fine;
  fine.spacing_m = 0.012;
  fine.max_samples_per_link = 1500;
  s.samples = sampleLinkSurfaces(s.robot, fine);
  s.T_truth.translation() = Eigen::Vector3d(0.4, -0.2, 0.0);
  s.q_truth = Eigen::VectorXd::Zero(s.robot.dof());
  const double q[] = {20, -25, 20, 35, -40, 60};
  for (int j = 0; j < s.robot.dof() && j < 6; ++j) s.q_truth[j] = q[j] * kDeg;
  s.scan.stations = {Eigen::Vector3d(3.0, -2.0, 1.6), Eigen::Vector3d(-2.0, 2.5, 2.0)};

  // The scan: link surfaces (denser samples than the model's, another seed) with 1 mm noise,
  // as seen from the station they face, then the floor and a cloud of clutter.
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0.0, 0.001);
  LinkSurfaceSampleParams dense;
  dense.spacing_m = 0.006;
  dense.seed = 99;
  const LinkSurfaceSamples surface = sampleLinkSurfaces(s.robot, dense);
  const auto T_links = forwardKinematics(s.robot, s.T_truth, s.q_truth);
  for (std::size_t l = 0; l < surface.links.size(); ++l) {
    for (std::size_t i = 0; i < surface.links[l].size(); ++i) {
      const Eigen::Vector3d x = T_links[l] * surface.links[l].points[i];
      const Eigen::Vector3d n = T_links[l].linear() * surface.links[l].normals[i];
      for (std::size_t st = 0; st < s.scan.stations.size(); ++st) {
        if (n.dot(s.scan.stations[st] - x) <= 0.0) continue;
        s.scan.points.push_back(x + noise(rng) * n);
        s.scan.station.push_back(std::int32_t(st));
        break;
      }
    }
  }
  std::uniform_real_distribution<double> u(-1.5, 1.5), h(0.0, 2.0);
  for (int k = 0; k < 20000; ++k) {
    s.scan.points.push_back(s.T_truth.translation() + Eigen::Vector3d(u(rng), u(rng), noise(rng)));
    s.scan.station.push_back(0);
  }
  for (int k = 0; k < 20000; ++k) {
    s.scan.points.push_back(s.T_truth.translation() + Eigen::Vector3d(u(rng), u(rng), h(rng)));
    s.scan.station.push_back(k % 2);
  }
  s.scan.sparse.assign(s.scan.points.size(), 0);
  for (std::size_t i = 0; i < s.scan.points.size(); i += 3) s.scan.sparse[i] = 1;
  return s;
}

RefinementParams verified() {
  RefinementParams p;
  p.verify_scan_cull = true;
  return p;
}

TEST(ChainRefinementCull, NoPointItLeavesOutLiesWithinTheTrimWhileTheLinksTravel) {
  const Scene s = makeScene();
  const ChainRefinement refinement(s.robot, s.samples, s.scan);
  const int n = 6 + s.robot.dof();
  // 8 cm off: the base travels farther than the first cull's room to move (reach - trim = 6 cm).
  Eigen::Isometry3d T0 = s.T_truth;
  T0.translation() += Eigen::Vector3d(0.07, -0.03, 0.02);
  T0.linear() = Eigen::AngleAxisd(2.0 * kDeg, Eigen::Vector3d::UnitZ()).toRotationMatrix() * T0.linear();
  Eigen::VectorXd q0 = s.q_truth;
  for (int j = 0; j < s.robot.dof(); ++j) q0[j] += (j % 2 ? -3.0 : 3.0) * kDeg;
  const std::vector<std::uint8_t> all(s.robot.links.size(), 1);
  const RefinementResult a = refinement.refine(T0, q0, Eigen::MatrixXd::Identity(n, n), all, verified());
  EXPECT_TRUE(a.converged);
  EXPECT_GT(a.scan_cull_builds, 1);
  EXPECT_LT((a.q - s.q_truth).cwiseAbs().maxCoeff(), 0.05 * kDeg);
  EXPECT_LT((a.T_world_base.translation() - s.T_truth.translation()).norm(), 5e-4);

  // A sequential stage: the second joint alone, its link alone, from 8 degrees off.
  Eigen::VectorXd q1 = s.q_truth;
  q1[1] += 8.0 * kDeg;
  std::vector<std::uint8_t> carried(s.robot.links.size(), 0);
  carried[std::size_t(s.robot.joints[std::size_t(s.robot.actuated_joints[1])].child_link)] = 1;
  Eigen::MatrixXd basis = Eigen::MatrixXd::Zero(n, 1);
  basis(7, 0) = 1.0;
  const RefinementResult c = refinement.refine(s.T_truth, q1, basis, carried, verified());
  EXPECT_GT(c.scan_cull_builds, 1);
  EXPECT_LT(std::abs(c.q[1] - s.q_truth[1]), 0.05 * kDeg);

  // The search has teeth: a cull reaching less far than the trim leaves out points it should read.
  RefinementParams short_reach = verified();
  short_reach.scan_cull_slack_m = -0.08;
  EXPECT_THROW(refinement.refine(T0, q0, Eigen::MatrixXd::Identity(n, n), all, short_reach), InternalError);
}

}  // namespace
}  // namespace twin
