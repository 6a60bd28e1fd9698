// The articulated fit, ours against the naive baseline the issue names: PCL GICP run link by link in
// Kawasaki's order (base link 6 DoF, then each joint's links, the GICP rotation projected on the joint
// axis), side by side on the same synthesized cells, with time, joint error and the ratio.
//
// The baseline runs twice: from the rough base pose with every joint at 0 (what it would get in
// practice), and from our coarse search's best candidate (the same start as our refinement, so the
// refinement stages alone are compared).
//
//   articulated_fit_bench SYNTH_DIR...   (folders written by `twin synth`; default: the demo cell,
//                                         synthesized into /tmp/twin_fit_bench by the twin binary
//                                         given as TWIN, or skipped with a message)
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/registration/gicp.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "reconstruction/articulated_fit.h"
#include "reconstruction/internal/chain_model.h"
#include "reconstruction/link_surface_samples.h"
#include "reconstruction/scan_distance_field.h"
#include "reconstruction/voxel_subsample.h"
#include "twin/core/cell_config.h"
#include "twin/core/kinematics.h"
#include "twin/core/point_io.h"
#include "twin/core/robot_loader.h"

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
constexpr double kDeg = M_PI / 180.0;

struct Truth {
  Eigen::Isometry3d T_world_base = Eigen::Isometry3d::Identity();
  Eigen::VectorXd q;
};

Truth readTruth(const fs::path& state, const twin::RobotModel& robot) {
  std::ifstream f(state);
  const auto r = nlohmann::json::parse(f).at("robots").at(0);
  Truth t;
  Eigen::Matrix4d M;
  for (int k = 0; k < 16; ++k) M(k / 4, k % 4) = r.at("T_world_base")[std::size_t(k)].get<double>();
  t.T_world_base = Eigen::Isometry3d(M);
  const auto names = robot.jointNames();
  t.q.resize(robot.dof());
  for (int i = 0; i < robot.dof(); ++i) t.q[i] = r.at("joints").at(names[std::size_t(i)]).at("rad").get<double>();
  return t;
}

struct Score {
  double median_deg = 0, max_deg = 0, base_mm = 0, seconds = 0;
};

Score score(const Truth& t, const Eigen::Isometry3d& T, const Eigen::VectorXd& q, double seconds) {
  std::vector<double> e;
  for (int i = 0; i < q.size(); ++i) e.push_back(std::abs(std::remainder(q[i] - t.q[i], 2 * M_PI)) / kDeg);
  std::sort(e.begin(), e.end());
  Score s;
  s.median_deg = e.size() % 2 ? e[e.size() / 2] : 0.5 * (e[e.size() / 2 - 1] + e[e.size() / 2]);
  s.max_deg = e.back();
  s.base_mm = (T.translation() - t.T_world_base.translation()).norm() * 1e3;
  s.seconds = seconds;
  return s;
}

// PCL GICP, link group by link group (Kawasaki's order), from (T, q).
void gicpChain(const twin::RobotModel& robot, const twin::LinkSurfaceSamples& samples,
               const std::vector<Eigen::Vector3f>& scan, Eigen::Isometry3d& T, Eigen::VectorXd& q) {
  const twin::fit::ChainGroups groups = twin::fit::chainGroups(robot);
  for (std::size_t g = 0; g < groups.groups.size(); ++g) {
    const auto poses = twin::forwardKinematics(robot, T, q);
    pcl::PointCloud<pcl::PointXYZ>::Ptr src(new pcl::PointCloud<pcl::PointXYZ>), dst(new pcl::PointCloud<pcl::PointXYZ>);
    Eigen::AlignedBox3d box;
    for (int l : groups.groups[g])
      for (const auto& p : samples.links[std::size_t(l)].points) {
        const Eigen::Vector3d x = poses[std::size_t(l)] * p;
        src->push_back(pcl::PointXYZ(float(x.x()), float(x.y()), float(x.z())));
        box.extend(x);
      }
    if (src->size() < 20) continue;
    const Eigen::Vector3d pad = Eigen::Vector3d::Constant(0.15);
    for (const auto& p : scan)
      if (Eigen::AlignedBox3d(box.min() - pad, box.max() + pad).contains(p.cast<double>()))
        dst->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
    if (dst->size() < 20) continue;
    pcl::GeneralizedIterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ> gicp;
    gicp.setInputSource(src);
    gicp.setInputTarget(dst);
    gicp.setMaxCorrespondenceDistance(0.05);  // PCL's default is 5 m (LIBRARY_NOTES)
    gicp.setMaximumIterations(50);
    pcl::PointCloud<pcl::PointXYZ> aligned;
    gicp.align(aligned);
    const Eigen::Isometry3d D(gicp.getFinalTransformation().cast<double>());
    if (g == 0) {
      T = D * T;
      continue;
    }
    // Constrain to the joint: the rotation of the group's first link, projected on its joint axis.
    const int link = groups.groups[g].front();
    const twin::Joint& j = robot.joints[std::size_t(robot.links[std::size_t(link)].parent_joint)];
    const Eigen::Matrix3d R_rel = poses[std::size_t(link)].linear().transpose() * D.linear() * poses[std::size_t(link)].linear();
    const Eigen::AngleAxisd aa(R_rel);
    if (j.type != twin::JointType::kPrismatic) q[int(g) - 1] += aa.angle() * aa.axis().dot(j.axis);
    twin::fit::clampToLimits(robot, q);
  }
}

void benchCell(const fs::path& dir) {
  const twin::CellConfig cell = twin::loadCellConfig(dir / "cell.yaml");
  const twin::RobotModel robot = twin::loadRobotModel(cell.robots.at(0).urdf);
  twin::PointCloud scan;
  for (const auto& s : cell.scans) scan.append(twin::readPointCloud(s.file));
  const Truth truth = readTruth(dir / "truth" / "state.json", robot);
  std::printf("%s: %s, %zu points, %d joints\n", dir.string().c_str(), robot.name.c_str(), scan.size(), robot.dof());

  auto t0 = Clock::now();
  twin::ArticulatedFitParams fit_params;
  fit_params.seed = cell.seed + 1;  // as twin fit (fit_stage.cpp), so both measure the same fit
  const twin::ArticulatedFitResult ours =
      twin::fitArticulatedRobot(scan, robot, cell.robots[0].base, std::nullopt, fit_params);
  const Score s_ours = score(truth, ours.T_world_base, ours.q, std::chrono::duration<double>(Clock::now() - t0).count());

  // Baseline inputs: the same crop, thinned at the same fine voxel; link samples at 1 cm.
  std::vector<Eigen::Vector3f> near;
  const double radius = twin::robotReachBound(robot) + 0.7;
  for (const auto& p : scan.positions)
    if ((p.cast<double>() - cell.robots[0].base.translation()).norm() < radius) near.push_back(p);
  std::vector<Eigen::Vector3f> thin;
  for (std::size_t i : twin::voxelSubsample(near, 0.01)) thin.push_back(near[i]);
  twin::LinkSurfaceSampleParams sp;
  sp.spacing_m = 0.01;
  sp.max_samples_per_link = 4000;
  const twin::LinkSurfaceSamples samples = twin::sampleLinkSurfaces(robot, sp);

  t0 = Clock::now();
  Eigen::Isometry3d T = cell.robots[0].base;
  Eigen::VectorXd q = Eigen::VectorXd::Zero(robot.dof());
  twin::fit::clampToLimits(robot, q);
  gicpChain(robot, samples, thin, T, q);
  const Score s_naive = score(truth, T, q, std::chrono::duration<double>(Clock::now() - t0).count());

  // From our coarse candidate: rebuild it (coarse search alone) and time GICP from there.
  twin::DistanceFieldParams dfp;
  const std::vector<Eigen::Vector3f>& coarse = thin;  // the same 1 cm thinning as the fit's coarse stage
  Eigen::AlignedBox3d box;
  for (const auto& p : coarse) box.extend(p.cast<double>());
  box.extend(box.min() - Eigen::Vector3d::Constant(0.1));
  box.extend(box.max() + Eigen::Vector3d::Constant(0.1));
  const twin::ScanDistanceField field(coarse, box, dfp);
  twin::LinkSurfaceSampleParams csp;
  csp.spacing_m = 0.02;
  csp.max_samples_per_link = 250;
  std::vector<Eigen::Vector3d> stations;
  for (const auto& g : scan.scans) stations.push_back(g.T_world_scanner.translation());
  const auto cand = twin::coarseChainSearch(robot, twin::sampleLinkSurfaces(robot, csp), field, stations,
                                            cell.robots[0].base, std::nullopt);
  t0 = Clock::now();
  T = cand.candidates.at(0).T_world_base;
  q = cand.candidates.at(0).q;
  gicpChain(robot, samples, thin, T, q);
  const Score s_gicp = score(truth, T, q, std::chrono::duration<double>(Clock::now() - t0).count() + ours.coarse_seconds);

  std::printf("  %-34s %9s %12s %12s %10s\n", "method", "time s", "median deg", "max deg", "base mm");
  const auto row = [](const char* name, const Score& s) {
    std::printf("  %-34s %9.2f %12.4f %12.4f %10.2f\n", name, s.seconds, s.median_deg, s.max_deg, s.base_mm);
  };
  row("ours (coarse + sequential + LM)", s_ours);
  row("PCL GICP link by link, rough start", s_naive);
  row("PCL GICP link by link, our coarse", s_gicp);
  std::printf("  time ratio GICP(our coarse)/ours: %.2fx; max joint error ratio: %.1fx\n", s_gicp.seconds / s_ours.seconds,
              s_gicp.max_deg / std::max(1e-9, s_ours.max_deg));
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<fs::path> dirs;
  for (int i = 1; i < argc; ++i) dirs.emplace_back(argv[i]);
  if (dirs.empty()) {
    std::fprintf(stderr, "usage: articulated_fit_bench SYNTH_DIR... (folders written by twin synth)\n");
    return 2;
  }
  for (const auto& d : dirs) benchCell(d);
  return 0;
}
