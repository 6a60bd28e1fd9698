// Tracking a harness out of its clamps (clamp_rope_tracking.h) on analytic tubes: a sagging tube
// between two facing clamps, crossed by a thicker tube that passes through it (as simulated ropes
// can), and the known-radius circle fit the tracking steps with.
#include "reconstruction/clamp_rope_tracking.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <memory>
#include <random>

#include "test_clamps.h"
#include "twin/core/mesh_primitives.h"

namespace twin {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(FitCircleCentre, RecoversTheCentreOfAHalfSeenArc) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> noise(0.0, 0.0005);
  const Eigen::Vector2d centre(0.004, -0.003);
  const double r = 0.02;
  std::vector<Eigen::Vector2d> pts;
  for (int k = 0; k <= 30; ++k) {  // the visible half only
    const double a = kPi * k / 30.0;
    pts.push_back(centre + (r + noise(rng)) * Eigen::Vector2d(std::cos(a), std::sin(a)));
  }
  pts.emplace_back(0.05, 0.05);  // an outlier
  const Eigen::Vector2d c = fitCircleCentre(pts, r, Eigen::Vector2d::Zero(), 0.006, r);
  EXPECT_NEAR((c - centre).norm(), 0.0, 0.001);
  // Fewer than three points: the start.
  EXPECT_EQ(fitCircleCentre({pts[0], pts[1]}, r, Eigen::Vector2d(1, 2), 0.006, r), Eigen::Vector2d(1, 2));
}

ClampCuttingPlanes clampAt(const Eigen::Vector3d& at, double yaw, int index) { return test::ringClampAt(at, yaw, index); }

// Surface points of a tube of radius r around `axis(s)`, s in [s0, s1], every `step` along it and
// every 12 degrees around it; `skip(p)` drops points (inside another tube).
template <class Axis, class Skip>
void sampleTube(std::vector<Eigen::Vector3f>& out, std::vector<int>& tag, int id, Axis axis, double s0, double s1,
                double r, Skip skip, std::mt19937_64& rng) {
  std::normal_distribution<double> noise(0.0, 0.0005);
  const double step = 0.005;
  for (double s = s0; s <= s1; s += step) {
    const Eigen::Vector3d c = axis(s);
    const Eigen::Vector3d t = (axis(s + 1e-4) - axis(s - 1e-4)).normalized();
    const Eigen::Vector3d e1 = t.unitOrthogonal(), e2 = t.cross(e1);
    for (int k = 0; k < 30; ++k) {
      const double a = 2 * kPi * k / 30.0;
      const Eigen::Vector3d p = c + (r + noise(rng)) * (std::cos(a) * e1 + std::sin(a) * e2);
      if (skip(p)) continue;
      out.push_back(p.cast<float>());
      tag.push_back(id);
    }
  }
}

// Tracks the tubes' points out of the clamps (noise 0.5 mm), points given to their tracks.
std::unique_ptr<RopeTracker> trackTubes(const std::vector<Eigen::Vector3f>& pts, const std::vector<ClampCuttingPlanes>& clamps,
                                        const std::vector<double>& radii, RopeTrackParams params = {}) {
  params.noise_sigma_m = 0.0005;
  auto tracker = std::make_unique<RopeTracker>(pts, clamps, params);
  tracker->trackFromClamps(radii);
  tracker->finish();
  return tracker;
}

TEST(RopeTracker, FollowsASaggingTubeFromClampToClampThroughACrossingOne) {
  // Clamp 0 at the origin, clamp 1 at x = 1 facing it; the tube sags 15 cm between them and
  // leaves both along their axes.
  const std::vector<ClampCuttingPlanes> clamps = {clampAt({0, 0, 0}, 0.0, 0), clampAt({1, 0, 0}, kPi, 1)};
  auto rope = [](double s) { return Eigen::Vector3d(s, 0, -0.15 * 0.5 * (1 - std::cos(2 * kPi * s))); };
  const double r = 0.025, R = 0.04;
  // A thicker tube along y through the sag, each tube's points inside the other hidden.
  auto cross = [](double s) { return Eigen::Vector3d(0.5, s, -0.15); };
  auto inCross = [&](const Eigen::Vector3d& p) { return std::hypot(p.x() - 0.5, p.z() + 0.15) < R; };
  auto inRope = [&](const Eigen::Vector3d& p) {
    double best = 1e9;
    for (double s = 0.4; s <= 0.6; s += 0.001) best = std::min(best, (rope(s) - p).norm());
    return best < r;
  };
  std::vector<Eigen::Vector3f> pts;
  std::vector<int> tag;
  std::mt19937_64 rng(5);
  sampleTube(pts, tag, 0, rope, 0.02, 0.98, r, inCross, rng);
  sampleTube(pts, tag, 1, cross, -0.4, 0.4, R, inRope, rng);

  RopeTrackParams params;
  params.noise_sigma_m = 0.0005;
  RopeTracker tracker(pts, clamps, params);
  tracker.trackFromClamps({r, r});
  tracker.finish();
  const auto& tracks = tracker.tracks();
  ASSERT_GE(tracks.size(), 1u);
  // The first track leaves clamp 0 through its upper surface and enters clamp 1 through its upper
  // surface (its +x faces clamp 0); the lower surfaces hold nothing.
  EXPECT_EQ(tracks[0].clamp, 0);
  EXPECT_EQ(tracks[0].face, 1);
  EXPECT_EQ(tracks[0].end, RopeTrack::End::kClamp);
  EXPECT_EQ(tracks[0].end_clamp, 1);
  EXPECT_EQ(tracks[0].end_face, 1);
  EXPECT_NEAR(tracks[0].length_m, 1.05, 0.1);  // the arc length between the faces
  for (const RopeTrack& t : tracks) {
    EXPECT_NE(t.face, -1) << "track out of a surface with no harness, clamp " << t.clamp;
    if (t.clamp == 1) EXPECT_EQ(t.end, RopeTrack::End::kTrack);  // runs back along track 0
  }
  // The centerline stays within half a radius of the tube axis.
  for (const Eigen::Vector3d& c : tracks[0].centerline) {
    double best = 1e9;
    for (double s = 0.0; s <= 1.0; s += 0.0005) best = std::min(best, (rope(s) - c).norm());
    EXPECT_LT(best, 0.5 * r) << c.transpose();
  }
  std::size_t rope_points = 0, rope_claimed = 0, cross_points = 0, cross_claimed = 0;
  for (std::size_t k = 0; k < pts.size(); ++k) {
    const bool claimed = tracker.owner()[k] >= 0;
    (tag[k] == 0 ? rope_points : cross_points) += 1;
    (tag[k] == 0 ? rope_claimed : cross_claimed) += claimed ? 1 : 0;
  }
  EXPECT_GE(double(rope_claimed), 0.97 * double(rope_points));
  EXPECT_LE(double(cross_claimed), 0.05 * double(cross_points));  // where the surfaces meet
}

TEST(RopeTracker, FreeStartFollowsTheTubeAndReleaseGivesPointsBack) {
  std::vector<Eigen::Vector3f> pts;
  std::vector<int> tag;
  std::mt19937_64 rng(9);
  auto line = [](double s) { return Eigen::Vector3d(s, 0.0, 0.0); };
  sampleTube(pts, tag, 0, line, 0.0, 0.5, 0.02, [](const Eigen::Vector3d&) { return false; }, rng);
  RopeTracker tracker(pts, {}, RopeTrackParams{});
  const int id = tracker.trackFrom(Eigen::Vector3d(0.05, 0.02, 0.0), Eigen::Vector3d::UnitX(), 0.02);
  ASSERT_EQ(id, 0);
  tracker.finish();
  EXPECT_EQ(tracker.tracks()[0].end, RopeTrack::End::kOpen);
  EXPECT_GT(tracker.tracks()[0].points.size(), pts.size() * 8 / 10);  // from x = 0.05 on
  tracker.release(id);
  for (std::int32_t o : tracker.owner()) EXPECT_EQ(o, -1);
  EXPECT_TRUE(tracker.tracks()[0].released);
}

// Tube A (radius 0.025) sags from clamp 0 to clamp 1 and is tracked first. Clamp 2 (bore
// 0.016) stands beside it, its axis across A: A passes 4 cm beyond clamp 2's lower face.
// `own(s)` is the axis of clamp 2's own harness (tag 1) for s in [s0, s1].
constexpr double kTubeA = 0.025, kOwn = 0.016;
const Eigen::Vector3d kAt2(0.3, 0.067, -0.15 * 0.5 * (1 - std::cos(2 * kPi * 0.3)));

template <class Own>
std::unique_ptr<RopeTracker> trackBesideTubeA(Own own, double s0, double s1, unsigned seed, std::vector<Eigen::Vector3f>& pts,
                                              std::vector<int>& tag) {
  const std::vector<ClampCuttingPlanes> clamps = {clampAt({0, 0, 0}, 0.0, 0), clampAt({1, 0, 0}, kPi, 1),
                                                  clampAt(kAt2, kPi / 2, 2)};
  auto tubeA = [](double s) { return Eigen::Vector3d(s, 0, -0.15 * 0.5 * (1 - std::cos(2 * kPi * s))); };
  std::mt19937_64 rng(seed);
  const auto none = [](const Eigen::Vector3d&) { return false; };
  sampleTube(pts, tag, 0, tubeA, 0.02, 0.98, kTubeA, none, rng);
  sampleTube(pts, tag, 1, own, s0, s1, kOwn, none, rng);
  return trackTubes(pts, clamps, {kTubeA, kTubeA, kOwn});
}

TEST(RopeTracker, AFaceThatAnotherHarnessPassesAcrossDoesNotTrackIt) {
  // Clamp 2's own harness leaves its upper face straight on.
  std::vector<Eigen::Vector3f> pts;
  std::vector<int> tag;
  auto own = [](double s) { return Eigen::Vector3d(kAt2.x(), s, kAt2.z()); };
  const auto tracker = trackBesideTubeA(own, kAt2.y() + 0.02, kAt2.y() + 0.35, 11, pts, tag);
  std::size_t from_upper = 0;
  for (const RopeTrack& t : tracker->tracks()) {
    if (t.clamp != 2) continue;
    EXPECT_EQ(t.face, 1) << "a track out of the face that tube A passes";
    ++from_upper;
  }
  EXPECT_EQ(from_upper, 1u);
  // Every point keeps to its own tube's tracks.
  std::size_t wrong = 0, a_points = 0, a_claimed = 0;
  for (std::size_t k = 0; k < pts.size(); ++k) {
    const std::int32_t o = tracker->owner()[k];
    if (tag[k] == 0) {
      ++a_points;
      if (o >= 0) ++a_claimed;
    }
    if (o >= 0 && (tracker->tracks()[std::size_t(o)].clamp == 2) != (tag[k] == 1)) ++wrong;
  }
  EXPECT_GE(double(a_claimed), 0.97 * double(a_points));
  EXPECT_EQ(wrong, 0u);
}

TEST(RopeTracker, AClampWhoseHarnessBendsAwayAtOnceIsFoundAroundIt) {
  // Clamp 2's own harness leaves the bore in a tight bend and runs up beside the clamp body,
  // behind its upper face: neither face sees it straight ahead.
  std::vector<Eigen::Vector3f> pts;
  std::vector<int> tag;
  auto own = [](double s) { return Eigen::Vector3d(kAt2.x(), kAt2.y(), kAt2.z() + s); };
  const auto tracker_ptr = trackBesideTubeA(own, 0.07, 0.40, 13, pts, tag);
  const RopeTracker& tracker = *tracker_ptr;
  int found = -1;
  for (std::size_t t = 0; t < tracker.tracks().size(); ++t) {
    if (tracker.tracks()[t].clamp == 2) {
      EXPECT_EQ(found, -1) << "two tracks for clamp 2";
      found = int(t);
    }
  }
  ASSERT_GE(found, 0);
  std::size_t own_points = 0, own_claimed = 0, a_taken = 0;
  for (std::size_t k = 0; k < pts.size(); ++k) {
    const bool mine = tracker.owner()[k] == found;
    if (tag[k] == 1) {
      ++own_points;
      if (mine) ++own_claimed;
    } else if (mine) {
      ++a_taken;
    }
  }
  EXPECT_GE(double(own_claimed), 0.9 * double(own_points));
  EXPECT_EQ(a_taken, 0u);
  // Its centerline runs up the harness axis.
  for (const Eigen::Vector3d& c : tracker.tracks()[std::size_t(found)].centerline) {
    EXPECT_LT(std::hypot(c.x() - kAt2.x(), c.y() - kAt2.y()), 0.5 * kOwn) << c.transpose();
  }
}

TEST(RopeTracker, ATrackCrossingOverAThickerTubeKeepsItsCourse) {
  // A thin harness lies across a thicker untracked tube (a static pack) and continues straight
  // on; the track must not turn onto the thicker tube's surface, which is tighter than the thin
  // harness can bend.
  const std::vector<ClampCuttingPlanes> clamps = {clampAt({0, 0, 0}, 0.0, 0)};
  const double r = 0.016, R = 0.025;
  auto thin = [](double s) { return Eigen::Vector3d(s, 0, 0); };
  // The thick tube's axis is skew to the thin one, 60 degrees down from the horizontal, and
  // touches it from below at x = 0.3 (offset along the common perpendicular).
  const Eigen::Vector3d d(0, 0.5, -std::sqrt(0.75)), n = -Eigen::Vector3d::UnitX().cross(d);
  const Eigen::Vector3d foot = Eigen::Vector3d(0.3, 0, 0) + (r + R) * n;
  auto thick = [&](double s) { return Eigen::Vector3d(foot + s * d); };
  auto inThin = [&](const Eigen::Vector3d& p) { return std::hypot(p.y(), p.z()) < r; };
  auto inThick = [&](const Eigen::Vector3d& p) { return (p - foot - (p - foot).dot(d) * d).norm() < R; };
  // Seen from above: the thin harness shows its upper side only, and near the crossing (where
  // it rests on the thick tube) one point in three of it.
  int count = 0;
  auto hiddenThin = [&](const Eigen::Vector3d& p) {
    if (inThick(p) || p.z() < -0.3 * r) return true;
    return p.x() > 0.22 && p.x() < 0.42 && (count++ % 3) != 0;
  };
  std::vector<Eigen::Vector3f> pts;
  std::vector<int> tag;
  std::mt19937_64 rng(17);
  sampleTube(pts, tag, 0, thin, 0.02, 0.6, r, hiddenThin, rng);
  sampleTube(pts, tag, 1, thick, -0.4, 0.4, R, inThin, rng);
  const auto tracker_ptr = trackTubes(pts, clamps, {r});
  const RopeTracker& tracker = *tracker_ptr;
  ASSERT_GE(tracker.tracks().size(), 1u);
  const RopeTrack& t = tracker.tracks()[0];
  EXPECT_GT(t.centerline.back().x(), 0.55);
  // It may be drawn towards the thick tube where it rests on it, but stays on its own harness.
  for (const Eigen::Vector3d& c : t.centerline) EXPECT_LT(std::hypot(c.y(), c.z()), r) << c.transpose();
  std::size_t thick_taken = 0, thick_points = 0;
  for (std::size_t k = 0; k < pts.size(); ++k) {
    if (tag[k] != 1) continue;
    ++thick_points;
    if (tracker.owner()[k] >= 0) ++thick_taken;
  }
  EXPECT_LT(double(thick_taken), 0.05 * double(thick_points));
}

TEST(RopeTracker, WhatALostTrackClaimedRidingAThickerTubeIsListedApart) {
  // A thin harness rests along the top of a thicker untracked tube (a static pack) and then goes
  // out of sight; the thick tube runs on. Its top surface lies a thin radius below the thin axis,
  // inside the claim band, so the track that lost its harness follows it, fitting its circle to
  // points of another radius, until it loses that too. What it claimed there is its rode_points.
  const std::vector<ClampCuttingPlanes> clamps = {clampAt({0, 0, 0}, 0.0, 0)};
  const double r = 0.016, R = 0.025;
  auto thin = [](double s) { return Eigen::Vector3d(s, 0, 0); };
  auto thick = [&](double s) { return Eigen::Vector3d(s, 0, -(r + R)); };
  const double vanish = 0.35;
  // Seen from above: the upper side of each, the thick one's top hidden under the thin one
  // where it lies beneath it.
  auto hiddenThin = [&](const Eigen::Vector3d& p) { return p.z() < -0.3 * r || p.x() > vanish; };
  auto hiddenThick = [&](const Eigen::Vector3d& p) {
    if (p.z() < -(r + R)) return true;
    return p.x() < vanish + 0.02 && std::abs(p.y()) < r;
  };
  std::vector<Eigen::Vector3f> pts;
  std::vector<int> tag;
  std::mt19937_64 rng(23);
  sampleTube(pts, tag, 0, thin, 0.02, 0.6, r, hiddenThin, rng);
  sampleTube(pts, tag, 1, thick, 0.15, 0.9, R, hiddenThick, rng);
  // The share of a tube's points (beyond from_x) that the track holds as its harness's own.
  const auto own = [&](const RopeTracker& tracker, int id, double from_x) {
    const RopeTrack& t = tracker.tracks()[0];
    std::size_t n = 0, of = 0;
    for (std::size_t k = 0; k < pts.size(); ++k) {
      if (tag[k] != id || pts[k].x() < from_x) continue;
      ++of;
      const bool rode = std::binary_search(t.rode_points.begin(), t.rode_points.end(), std::uint32_t(k));
      if (tracker.owner()[k] == 0 && !rode) ++n;
    }
    return double(n) / double(std::max<std::size_t>(of, 1));
  };

  const auto tracker = trackTubes(pts, clamps, {r});
  ASSERT_GE(tracker->tracks().size(), 1u);
  const RopeTrack& t = tracker->tracks()[0];
  EXPECT_EQ(t.end, RopeTrack::End::kOpen);
  EXPECT_GT(own(*tracker, 0, 0.1), 0.9);   // its own harness, out of the clamp's first radii
  EXPECT_LT(own(*tracker, 1, vanish + 0.05), 0.02);
  // Where it started riding: within a few steps of where its harness vanished.
  ASSERT_LT(t.rode_from, t.centerline.size());
  EXPECT_NEAR(t.centerline[t.rode_from].x(), vanish, 0.06) << t.centerline[t.rode_from].transpose();
  std::size_t rode_thick = 0;
  for (std::uint32_t k : t.rode_points) rode_thick += tag[k] == 1 ? 1 : 0;
  EXPECT_GT(rode_thick, 0.8 * double(t.rode_points.size()));

  // The trap is real: without the off-tube test the track takes the thick tube as its harness.
  RopeTrackParams riding;
  riding.off_tube_steps = 1000000;
  const auto rider = trackTubes(pts, clamps, {r}, riding);
  ASSERT_GE(rider->tracks().size(), 1u);
  EXPECT_TRUE(rider->tracks()[0].rode_points.empty());
  EXPECT_GT(own(*rider, 1, vanish + 0.05), 0.1);
}

}  // namespace
}  // namespace twin
