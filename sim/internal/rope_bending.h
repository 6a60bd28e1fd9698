// Bending of a rope as a discrete elastic rod without twist, integrated implicitly beside Bullet's
// position-based links (Bullet's own i <-> i+2 "bending links" have no physical stiffness: their
// effect depends on the iteration count and step).
//
// Energy: E = (k / 2) sum_i |x_{i-1} - 2 x_i + x_{i+1}|^2 with k = EI / l^3, which for links of
// length l equals sum_i (2 EI / l) sin^2(theta_i / 2) ~ sum_i EI theta_i^2 / (2 l), the
// Euler-Bernoulli energy EI kappa^2 / 2 per length with kappa = theta / l. The force -K x is linear
// in the node positions (K = k D^T D, D the second-difference operator), so one implicit Euler step
//   (M + h^2 K_ff) dv_f = h (-(K x)_f - h (K v)_f)
// is a pentadiagonal solve, factorised once per rope: unconditionally stable for any EI and step.
// Pinned nodes (the clamped ends) enter through x and their prescribed velocities.
// At rest the implicit form scales the bending force of a shape component of wavenumber q (rad/m)
// by 1 / (1 + h^2 EI q^4 / mu). With h = 1 ms, EI = 0.3 N m^2, mu = 0.8 kg/m that is < 1 % for
// q < 12.8 /m (wavelengths above 0.49 m) and 0.02 % for the boundary layer at a clamp, whose decay
// length is sqrt(EI / (mu g)) = 0.2 m: the equilibrium shape keeps its physical stiffness.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace twin::sim::internal {

class RopeBending {
 public:
  // Nodes 0..n-1; nodes first_free..last_free move, the others are pinned. `mass` per node (kg),
  // `k` = EI / l^3 (N/m), `h` the time step (s).
  RopeBending(int n, int first_free, int last_free, const std::vector<double>& mass, double k, double h);

  // Adds the implicit bending velocity change to the free nodes of v.
  void apply(const std::vector<Eigen::Vector3d>& x, std::vector<Eigen::Vector3d>& v) const;

  // Bending force -K x on every node (for equilibrium checks and diagnostics).
  std::vector<Eigen::Vector3d> force(const std::vector<Eigen::Vector3d>& x) const;

 private:
  int n_ = 0, first_ = 0, last_ = -1;
  double k_ = 0.0, h_ = 0.0;
  // Banded Cholesky factor of M_ff + h^2 K_ff: l0_ diagonal, l1_, l2_ sub-diagonals.
  std::vector<double> l0_, l1_, l2_;
};

}  // namespace twin::sim::internal
