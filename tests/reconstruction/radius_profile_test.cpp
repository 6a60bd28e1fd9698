// The radius profile along the arc length: a constant and a linearly tapering radius recovered
// from noisy sections, a gap bridged and marked interpolated, outlying sections dropped, and the
// conservative margin (an upper confidence bound) above the fit and shrinking with more sections.
#include "reconstruction/radius_profile.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace twin {
namespace {

struct Samples {
  std::vector<double> s, r;
  std::vector<bool> fitted;
};

Samples taper(double length, double step, double r0, double r1, double noise, std::uint64_t seed) {
  Samples out;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, noise);
  for (double s = 0.0; s <= length + 1e-9; s += step) {
    out.s.push_back(s);
    out.r.push_back(r0 + (r1 - r0) * s / length + g(rng));
    out.fitted.push_back(true);
  }
  return out;
}

TEST(RadiusProfile, RecoversATaperFromNoisySections) {
  const Samples in = taper(1.2, 0.01, 0.030, 0.020, 0.0006, 1);
  RadiusProfileParams p;
  p.confidence_z = 0.0;
  const RadiusProfile out = smoothRadiusProfile(in.s, in.r, in.fitted, p);
  ASSERT_EQ(out.radius_m.size(), in.s.size());
  double worst = 0.0;
  for (std::size_t i = 0; i < in.s.size(); ++i) {
    worst = std::max(worst, std::abs(out.radius_m[i] - (0.030 - 0.010 * in.s[i] / 1.2)));
    EXPECT_FALSE(out.interpolated[i]);
  }
  EXPECT_LT(worst, 0.0004);
  EXPECT_NEAR(out.residual_sigma_m, 0.0006, 0.0001);
}

TEST(RadiusProfile, GapIsBridgedAndMarked) {
  Samples in = taper(1.0, 0.01, 0.025, 0.025, 0.0004, 2);
  for (std::size_t i = 0; i < in.s.size(); ++i) {
    if (in.s[i] > 0.4 && in.s[i] < 0.6) {
      in.fitted[i] = false;
      in.r[i] = 99.0;  // must not be read
    }
  }
  const RadiusProfile out = smoothRadiusProfile(in.s, in.r, in.fitted);
  for (std::size_t i = 0; i < in.s.size(); ++i) {
    EXPECT_EQ(out.interpolated[i], !in.fitted[i]) << i;
    EXPECT_NEAR(out.fit_m[i], 0.025, 0.0005) << i;
  }
}

// A taper narrowing towards s = 0 with no sections over its first and last 10 cm (the clamp ends)
// and a hole in the middle: a guess is never narrower than the measured bound beside it (the end
// holds the nearest one, the hole at least the line between its two sides), where the spline alone
// would carry the trend on past the last section.
TEST(RadiusProfile, GuessesAreNeverNarrowerThanTheMeasuredBoundsBesideThem) {
  Samples in = taper(1.0, 0.01, 0.020, 0.030, 0.0003, 5);
  for (std::size_t i = 0; i < in.s.size(); ++i) {
    if (in.s[i] < 0.1 || in.s[i] > 0.9 || (in.s[i] > 0.45 && in.s[i] < 0.55)) in.fitted[i] = false;
  }
  const RadiusProfile out = smoothRadiusProfile(in.s, in.r, in.fitted);
  std::size_t first = 0, last = in.s.size() - 1;
  while (!in.fitted[first]) ++first;
  while (!in.fitted[last]) --last;
  for (std::size_t i = 0; i < in.s.size(); ++i) {
    ASSERT_EQ(out.interpolated[i], !in.fitted[i]) << i;
    if (i < first) EXPECT_GE(out.radius_m[i], out.radius_m[first]) << i;
    if (i > last) EXPECT_GE(out.radius_m[i], out.radius_m[last]) << i;
  }
  std::size_t a = 0;
  while (in.s[a] <= 0.45) ++a;
  std::size_t b = a;
  while (!in.fitted[b]) ++b;
  --a;  // the last fitted sample before the hole, b the first after it
  for (std::size_t i = a + 1; i < b; ++i) {
    const double t = (in.s[i] - in.s[a]) / (in.s[b] - in.s[a]);
    EXPECT_GE(out.radius_m[i], (1.0 - t) * out.radius_m[a] + t * out.radius_m[b] - 1e-12) << i;
  }
}

TEST(RadiusProfile, OutlyingSectionsAreDropped) {
  Samples in = taper(1.0, 0.01, 0.025, 0.025, 0.0003, 3);
  for (std::size_t i = 5; i < in.s.size(); i += 17) in.r[i] = 0.045;  // a clamp or a stray patch
  RadiusProfileParams p;
  p.confidence_z = 0.0;
  const RadiusProfile out = smoothRadiusProfile(in.s, in.r, in.fitted, p);
  EXPECT_GE(out.rejected, 5u);
  for (double r : out.radius_m) EXPECT_NEAR(r, 0.025, 0.0005);
}

TEST(RadiusProfile, MarginIsAnUpperBoundThatShrinksWithData) {
  const Samples coarse = taper(1.0, 0.04, 0.025, 0.025, 0.001, 4);
  const Samples fine = taper(1.0, 0.005, 0.025, 0.025, 0.001, 4);
  const RadiusProfile a = smoothRadiusProfile(coarse.s, coarse.r, coarse.fitted);
  const RadiusProfile b = smoothRadiusProfile(fine.s, fine.r, fine.fitted);
  double margin_a = 0.0, margin_b = 0.0;
  for (std::size_t i = 0; i < a.radius_m.size(); ++i) {
    EXPECT_GT(a.radius_m[i], a.fit_m[i]);
    margin_a += (a.radius_m[i] - a.fit_m[i]) / double(a.radius_m.size());
  }
  for (std::size_t i = 0; i < b.radius_m.size(); ++i) margin_b += (b.radius_m[i] - b.fit_m[i]) / double(b.radius_m.size());
  EXPECT_LT(margin_b, margin_a);
  EXPECT_GT(margin_b, 0.0);
}

TEST(RadiusProfile, NothingFittedUsesTheFallback) {
  const std::vector<double> s = {0.0, 0.01, 0.02};
  RadiusProfileParams p;
  p.fallback_radius_m = 0.017;
  const RadiusProfile out = smoothRadiusProfile(s, {0, 0, 0}, {false, false, false}, p);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(out.radius_m[i], 0.017);
    EXPECT_TRUE(out.interpolated[i]);
  }
}

}  // namespace
}  // namespace twin
