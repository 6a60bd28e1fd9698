#include "twin/core/internal/point_scan_pose.h"

#include <Eigen/SVD>
#include <cmath>

#include "twin/core/error.h"
#include "twin/core/internal/point_text_fields.h"

namespace twin::pointio {

std::optional<std::string> setScanPose(const Eigen::Matrix4d& m, ScanGrid& grid) {
  if (!m.allFinite()) return std::string("non-finite entries");
  if (std::abs(m(3, 0)) > 1e-9 || std::abs(m(3, 1)) > 1e-9 || std::abs(m(3, 2)) > 1e-9 ||
      std::abs(m(3, 3) - 1.0) > 1e-9) {
    return std::string("a projective map (the homogeneous part is not 0 0 0 1)");
  }
  const Eigen::Matrix3d a = m.topLeftCorner<3, 3>();
  // Polar decomposition a = R * S via the SVD: R = U V^T is the nearest rotation (Higham 1986).
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(a, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Vector3d sv = svd.singularValues();
  if (!(sv(2) > 1e-9 * std::max(1.0, sv(0)))) return std::string("a singular 3x3 part");
  if (a.determinant() < 0.0) return std::string("a mirroring 3x3 part (negative determinant)");
  // Exactly orthonormal matrices (ours, written with round-trip digits) are kept bit for bit.
  const double ortho = (a.transpose() * a - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  const Eigen::Matrix3d r =
      ortho < 1e-14 ? a : Eigen::Matrix3d(svd.matrixU() * svd.matrixV().transpose());
  grid.T_world_scanner = Eigen::Isometry3d::Identity();
  grid.T_world_scanner.linear() = r;
  grid.T_world_scanner.translation() = m.block<3, 1>(0, 3);
  // Rigid up to the rounding of six-decimal files: keep only the isometry. Anything else (a scale,
  // a shear) is kept whole, because the points went through it.
  const bool rigid = ortho < 1e-4;
  if (rigid) {
    grid.registration.reset();
  } else {
    Eigen::Affine3d full = Eigen::Affine3d::Identity();
    full.matrix() = m;
    grid.registration = full;
  }
  return std::nullopt;
}

namespace {

void appendNumber(std::string& s, double v) {
  char buf[40];
  s += ' ';
  s.append(buf, formatNumber(buf, v));
}

}  // namespace

std::string formatScanComment(std::size_t index, const ScanGrid& grid) {
  std::string s = "twin_scan " + std::to_string(index) + " " + std::to_string(grid.rows) + " " +
                  std::to_string(grid.cols);
  const Eigen::Matrix4d t = grid.T_world_scanner.matrix();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 4; ++c) appendNumber(s, t(r, c));
  }
  if (grid.registration) {
    s += " affine";
    const Eigen::Matrix4d a = grid.registration->matrix();
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 4; ++c) appendNumber(s, a(r, c));
    }
  }
  return s;
}

bool parseScanComment(std::string_view text, std::vector<ScanGrid>& scans, const std::string& file,
                      const std::string& where) {
  std::vector<std::string_view> f;
  splitBlank(text, f);
  if (f.empty() || f[0] != "twin_scan") return false;
  const char* kExpected = "twin_scan <index> <rows> <cols> <12 pose numbers> [affine <12 numbers>]";
  if (f.size() != 16 && !(f.size() == 29 && f[16] == "affine")) {
    throw InputError(file, where, "twin_scan comment", kExpected,
                     std::to_string(f.size()) + " words");
  }
  std::int64_t index = 0, rows = 0, cols = 0;
  if (parseNumber(f[1], index) != ParseStatus::kOk || index != std::int64_t(scans.size())) {
    throw InputError(file, where, "twin_scan index", "scan " + std::to_string(scans.size()) +
                     " (scans listed in order from 0)", std::string(f[1]));
  }
  if (parseNumber(f[2], rows) != ParseStatus::kOk || parseNumber(f[3], cols) != ParseStatus::kOk ||
      rows < 0 || cols < 0 || rows > (1 << 24) || cols > (1 << 24) ||
      rows * cols > std::int64_t(INT32_MAX)) {
    throw InputError(file, where, "twin_scan rows/cols",
                     "non-negative grid sizes with rows x cols < 2^31",
                     std::string(f[2]) + " x " + std::string(f[3]));
  }
  auto readMatrix = [&](std::size_t first) {
    Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 4; ++c) {
        const std::string_view tok = f[first + std::size_t(r * 4 + c)];
        const ParseStatus st = parseNumber(tok, m(r, c));
        if (st != ParseStatus::kOk) {
          throw InputError(file, where, "twin_scan pose", "a number", describeBadNumber(tok, st));
        }
      }
    }
    return m;
  };
  ScanGrid grid;
  grid.rows = static_cast<std::int32_t>(rows);
  grid.cols = static_cast<std::int32_t>(cols);
  const Eigen::Matrix4d pose = readMatrix(4);
  if (auto why = setScanPose(pose, grid)) {
    throw InputError(file, where, "twin_scan pose", "a rigid transform", *why);
  }
  const Eigen::Matrix3d rot = pose.topLeftCorner<3, 3>();
  if ((rot.transpose() * rot - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-6) {
    throw InputError(file, where, "twin_scan pose", "a rotation (orthonormal 3x3)",
                     "a matrix that scales or shears");
  }
  grid.T_world_scanner.linear() = rot;  // exactly as written, for bit-exact round trips
  grid.registration.reset();
  if (f.size() == 29) {
    const Eigen::Matrix4d affine = readMatrix(17);
    ScanGrid check;
    if (auto why = setScanPose(affine, check)) {
      throw InputError(file, where, "twin_scan affine", "an invertible affine map", *why);
    }
    Eigen::Affine3d a = Eigen::Affine3d::Identity();
    a.matrix() = affine;
    grid.registration = a;
  }
  scans.push_back(std::move(grid));
  return true;
}

}  // namespace twin::pointio
