// The catenary: the curve a perfectly flexible, inextensible rope of uniform weight takes between two
// suspension points (Huygens, Leibniz, Johann Bernoulli 1691). In the vertical plane through both
// points, with x horizontal from the first point and z up,
//   z(x) = z_a + a [cosh((x - x0) / a) - cosh(x0 / a)],   a = H / w  (horizontal tension / weight per m)
// and the arc length from the first point is s(x) = a [sinh((x - x0) / a) + sinh(x0 / a)].
// With h the horizontal span, v the rise and L the length, the parameter a follows from
//   sqrt(L^2 - v^2) = 2 a sinh(h / (2 a))
// and x0 = h/2 - a atanh(v / L). Everything is evaluated in product forms
// (cosh A - cosh B = 2 sinh((A+B)/2) sinh((A-B)/2)) so that near-taut ropes (a -> infinity) keep
// full precision.
//
// Uses: the initial shape of a simulated rope (sim/rope_simulation.h: Bullet resets link rest
// lengths to the current geometry, so the nodes must start on a curve of the rope's real length)
// and the oracle its equilibrium is tested against.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace twin::sim {

class Catenary {
 public:
  // The catenary of `length_m` from `a` to `b` under `gravity` (any non-zero direction; only its
  // direction matters). Throws twin::InputError (file `source`, empty = "<input>") for non-finite
  // points, a zero gravity, or a length not longer than the distance between the points. Points on
  // one plumb line give the limit shape: straight down from the higher point, straight up to the
  // other.
  static Catenary between(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double length_m,
                          const Eigen::Vector3d& gravity = Eigen::Vector3d(0, 0, -9.81),
                          const std::string& source = "");

  double length() const { return length_; }
  double span() const { return span_; }    // horizontal distance between the ends
  double rise() const { return rise_; }    // height of b above a
  // a = H / w in metres: the radius of curvature at the lowest point; 0 for a plumb-line pair.
  double parameter() const { return a_; }
  bool vertical() const { return vertical_; }

  const Eigen::Vector3d& start() const { return start_; }
  Eigen::Vector3d end() const;
  const Eigen::Vector3d& up() const { return up_; }
  const Eigen::Vector3d& horizontal() const { return horizontal_; }  // unit, from a towards b

  // Point at arc length s from a (clamped to [0, length]).
  Eigen::Vector3d pointAt(double s) const;
  // Unit tangent at arc length s, pointing towards increasing s.
  Eigen::Vector3d tangentAt(double s) const;
  // Horizontal coordinate x (from a, along horizontal()) and height above a at arc length s.
  double horizontalAt(double s) const;
  double heightAt(double x) const;  // z(x) - z_a, for x in [0, span]
  double arcLengthAt(double x) const;

  // The lowest point of the curve (an end if the vertex lies outside the span).
  Eigen::Vector3d lowestPoint() const;
  // Largest vertical distance of the curve below the chord from a to b (plumb-line pair: depth of
  // the loop below the lower end).
  double sagBelowChord() const;

  // segments + 1 points at equal arc-length spacing, the first at a and the last at b.
  std::vector<Eigen::Vector3d> sample(int segments) const;

 private:
  Eigen::Vector3d start_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d up_ = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d horizontal_ = Eigen::Vector3d::UnitX();
  double length_ = 0.0;
  double span_ = 0.0;
  double rise_ = 0.0;
  double a_ = 0.0;      // catenary parameter
  double xi_ = 0.0;     // span / (2 a)
  double beta_ = 0.0;   // atanh(rise / length)
  bool vertical_ = false;
  double drop_a_ = 0.0;  // plumb-line case: length of the branch hanging from a
};

}  // namespace twin::sim
