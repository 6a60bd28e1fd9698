#include "sim/internal/rope_bending.h"

#include <cmath>
#include <stdexcept>

namespace twin::sim::internal {
namespace {

// K y = k D^T D y: the fourth difference with the free-end boundary rows of D^T D.
std::vector<Eigen::Vector3d> applyK(const std::vector<Eigen::Vector3d>& y, double k) {
  const int n = static_cast<int>(y.size());
  std::vector<Eigen::Vector3d> b(n, Eigen::Vector3d::Zero()), out(n, Eigen::Vector3d::Zero());
  for (int j = 1; j + 1 < n; ++j) b[j] = y[j - 1] - 2.0 * y[j] + y[j + 1];
  for (int j = 1; j + 1 < n; ++j) {
    out[j - 1] += k * b[j];
    out[j] -= 2.0 * k * b[j];
    out[j + 1] += k * b[j];
  }
  return out;
}

}  // namespace

RopeBending::RopeBending(int n, int first_free, int last_free, const std::vector<double>& mass,
                         double k, double h)
    : n_(n), first_(first_free), last_(last_free), k_(k), h_(h) {
  if (n < 3 || first_free < 0 || last_free >= n || static_cast<int>(mass.size()) != n) {
    throw std::invalid_argument("RopeBending: bad node range");
  }
  const int m = std::max(0, last_ - first_ + 1);
  // Band of A = M_ff + h^2 K_ff: a0[i] = A(i,i), a1[i] = A(i,i-1), a2[i] = A(i,i-2).
  std::vector<double> a0(m, 0.0), a1(m, 0.0), a2(m, 0.0);
  for (int i = 0; i < m; ++i) a0[i] = mass[first_ + i];
  const double c[3] = {1.0, -2.0, 1.0};
  for (int j = 1; j + 1 < n; ++j) {
    for (int p = 0; p < 3; ++p) {
      for (int q = 0; q <= p; ++q) {
        const int np = j - 1 + p - first_, nq = j - 1 + q - first_;  // np >= nq
        if (np < 0 || np >= m || nq < 0 || nq >= m) continue;
        const double v = h * h * k * c[p] * c[q];
        if (np == nq) a0[np] += v;
        else if (np - nq == 1) a1[np] += v;
        else a2[np] += v;
      }
    }
  }
  // Banded Cholesky A = L L^T, bandwidth 2.
  l0_.assign(m, 0.0);
  l1_.assign(m, 0.0);
  l2_.assign(m, 0.0);
  for (int i = 0; i < m; ++i) {
    l2_[i] = i >= 2 ? a2[i] / l0_[i - 2] : 0.0;
    l1_[i] = i >= 1 ? (a1[i] - (i >= 2 ? l2_[i] * l1_[i - 1] : 0.0)) / l0_[i - 1] : 0.0;
    const double d = a0[i] - l1_[i] * l1_[i] - l2_[i] * l2_[i];
    if (!(d > 0.0)) throw std::invalid_argument("RopeBending: matrix not positive definite");
    l0_[i] = std::sqrt(d);
  }
}

std::vector<Eigen::Vector3d> RopeBending::force(const std::vector<Eigen::Vector3d>& x) const {
  std::vector<Eigen::Vector3d> f = applyK(x, k_);
  for (auto& v : f) v = -v;
  return f;
}

void RopeBending::apply(const std::vector<Eigen::Vector3d>& x, std::vector<Eigen::Vector3d>& v) const {
  const int m = static_cast<int>(l0_.size());
  if (m == 0 || k_ == 0.0) return;
  std::vector<Eigen::Vector3d> y(n_);
  for (int i = 0; i < n_; ++i) y[i] = x[i] + h_ * v[i];
  const std::vector<Eigen::Vector3d> ky = applyK(y, k_);  // K x + h K v
  std::vector<Eigen::Vector3d> r(m);
  for (int i = 0; i < m; ++i) r[i] = -h_ * ky[first_ + i];
  // Forward substitution L z = r, then back substitution L^T dv = z.
  for (int i = 0; i < m; ++i) {
    Eigen::Vector3d s = r[i];
    if (i >= 1) s -= l1_[i] * r[i - 1];
    if (i >= 2) s -= l2_[i] * r[i - 2];
    r[i] = s / l0_[i];
  }
  for (int i = m - 1; i >= 0; --i) {
    Eigen::Vector3d s = r[i];
    if (i + 1 < m) s -= l1_[i + 1] * r[i + 1];
    if (i + 2 < m) s -= l2_[i + 2] * r[i + 2];
    r[i] = s / l0_[i];
  }
  for (int i = 0; i < m; ++i) v[first_ + i] += r[i];
}

}  // namespace twin::sim::internal
