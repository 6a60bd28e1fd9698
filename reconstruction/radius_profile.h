// The radius of a harness as a function of arc length (harness-reconstruction-from-tls Sec. 5.2):
// the section radii fluctuate with local distortion and noise, so a smooth 1-D cubic spline is
// fitted to them (a penalised least-squares B-spline, Eilers and Marx 1996: uniform knots, a
// second-difference penalty on the coefficients, which also bridges gaps linearly). Sections
// without a fitted circle take the spline's value and are marked interpolated (Fig. 9d, red).
// Section radii far from the first fit (beyond outlier_factor robust sigmas) are dropped and the
// spline refitted.
//
// Conservative margin: the paper takes the farthest section point, which with TLS noise over-
// states the radius by a few noise sigmas. Here the margin is the spline's own uncertainty: the
// profile returned is the upper confidence bound fit + z * se(s), with se(s) the standard error of
// the penalised fit at s (from the residual scatter and the hat matrix). It shrinks with more
// sections instead of growing with the noise, which keeps the radius error in [0, +3 %].
#pragma once

#include <cstddef>
#include <vector>

namespace twin {

struct RadiusProfileParams {
  double knot_spacing_m = 0.10;
  double smoothing = 10.0;      // penalty weight relative to the number of sections per span
  double outlier_factor = 3.5;  // robust sigmas (1.4826 MAD) a section may deviate
  double confidence_z = 2.0;    // one-sided bound (2: about 97.7 %)
  double relative_margin = 0.0;  // extra share of the radius added on top (0: none)
  double fallback_radius_m = 0.01;  // when no section was fitted at all
};

struct RadiusProfile {
  std::vector<double> radius_m;    // per sample, with the margin
  std::vector<double> fit_m;       // per sample, the spline itself
  std::vector<bool> interpolated;  // per sample: no section fitted there
  std::size_t fitted = 0;          // sections used
  std::size_t rejected = 0;        // outlying section radii dropped
  double residual_sigma_m = 0.0;   // of the used sections about the spline
};

// Samples at arc lengths s (increasing); radius[i] valid where fitted[i].
RadiusProfile smoothRadiusProfile(const std::vector<double>& s, const std::vector<double>& radius,
                                  const std::vector<bool>& fitted, const RadiusProfileParams& params = {});

}  // namespace twin
