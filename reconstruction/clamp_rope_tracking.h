// Following a dynamic harness out of its clamps (harness-reconstruction-from-tls, Sec. 4.3: dynamic
// harnesses are secured at clamp positions and bounded by the clamps' mounting surfaces; Sec. 5.1,
// Algorithm 1 Step 3: a polyline grows along the harness under an angular constraint).
//
// A harness leaves a clamp through its bore, along the clamp's x axis, with the bore's radius. From
// each mounting surface that has harness points beyond it, a track steps along the harness: the
// points in a slab ahead of the current centre are fitted with a circle of that radius (robust
// Gauss-Newton from the predicted centre, in the plane across the track), the centre moves there,
// the direction turns no tighter than the minimum bend radius, and the slab points on the fitted tube
// surface are claimed (a point claimed twice goes to the track whose surface it fits better).
// Occlusion gaps up to max_gap_m are crossed straight ahead. Out of a clamp face, the first few
// radii are claimed only if most of their points are not another track's already: a face that
// another harness passes across shows that harness, not the clamp's own. A track ends where it enters a clamp
// along its bore, where it runs along an earlier track (the far end of the same harness, or the
// trunk a branch joins), or where the harness points run out; a lost track whose last steps fitted
// its tube badly had ridden another surface (a thicker pack its harness rested on), and the points
// it claimed there are listed apart (RopeTrack::rode_points).
//
// Tracking tells touching or crossing harnesses apart where a neighbour graph cannot: a harness
// that passes through or rests on another keeps its own axis and radius.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cstdint>
#include <memory>
#include <vector>

#include "reconstruction/clamp_cutting_planes.h"

namespace twin {

class NeighbourSearch;

struct RopeTrackParams {
  double slab_factor = 2.0;       // slab length ahead of the centre = slab_factor * radius
  double search_factor = 2.0;     // lateral search = search_factor * radius + 3 sigma
  double claim_factor = 0.4;      // claimed: | distance from axis - radius | <= claim_factor * radius
  double claim_min_m = 0.006;     // ... and at least this (+ 3 sigma)
  double max_gap_m = 0.10;        // occlusion crossed straight ahead (m)
  // Minimum bend radius of a harness in its radii (3 diameters; simulated dress packs bend at 7
  // radii or more, except where a clamp holds them).
  double min_bend_radius_factor = 6.0;
  double max_length_m = 10.0;
  std::size_t min_points = 6;     // in a slab for a circle fit (and to start a track)
  // Out of a clamp face, the first start_check_factor radii decide whether the track is the clamp's
  // own harness: it is not when most of the points it would claim there are another track's.
  double start_check_factor = 3.0;
  // Such a clamp's harness is then looked for among the free points within near_clamp_factor
  // radii of its body.
  double near_clamp_factor = 5.0;
  double noise_sigma_m = 0.002;
  // A step whose claimed points fit the tube with an RMS residual above this many times the
  // track's usual one (the median over its steps) is off the tube. A track that is lost (ends
  // open) after at least off_tube_steps such steps in a row, none on the tube after them, had left
  // its harness at the first of them and ridden another surface: the points it claimed in those
  // steps are its rode_points. A run that ends on the tube again is a crossing and stands.
  double off_tube_rms_factor = 3.0;
  std::size_t off_tube_steps = 3;
  // ... except the points of those steps that lie on the tube of the last good step's straight
  // extension, this many radii ahead (the harness went on a little before it was lost).
  double off_tube_keep_ahead_factor = 3.0;
};

// How far off a tube of `radius` a point may lie and still be claimed by it: |distance from the
// axis - radius| <= this (m).
inline double claimBand(const RopeTrackParams& params, double radius) {
  return std::max(params.claim_factor * radius, params.claim_min_m + 3.0 * params.noise_sigma_m);
}

struct RopeTrack {
  // kRides: out of a clamp face it followed another harness passing across the face (not kept).
  enum class End { kOpen, kClamp, kTrack, kRides };
  int clamp = -1;  // start: clamp index and mounting surface (-1 lower, +1 upper); -1 for a free start
  int face = 0;
  double radius_m = 0.0;
  std::vector<Eigen::Vector3d> centerline;  // centres, from the start outward
  std::vector<std::uint32_t> points;        // claimed, indices into the tracked point list
  End end = End::kOpen;
  int end_clamp = -1;  // kClamp: the clamp entered and the surface it entered through
  int end_face = 0;
  int end_track = -1;  // kTrack: the earlier track it runs along
  double length_m = 0.0;
  bool released = false;  // its points were given back (RopeTracker::release)
  // Claimed in the run of off-tube steps before it was lost (RopeTrackParams::off_tube_rms_factor),
  // still its own, increasing; centerline[rode_from...] are those steps' centres. They stay
  // claimed while the tracks are put together into harnesses (the track still shows where its
  // harness went), and are not its harness's points.
  std::vector<std::uint32_t> rode_points;
  std::size_t rode_from = 0;
};

class RopeTracker {
 public:
  RopeTracker(std::vector<Eigen::Vector3f> points, std::vector<ClampCuttingPlanes> clamps,
              const RopeTrackParams& params);
  ~RopeTracker();
  RopeTracker(const RopeTracker&) = delete;
  RopeTracker& operator=(const RopeTracker&) = delete;

  // Tracks out of every clamp surface (radii: the harness radius at each clamp), clamps in
  // order, lower surface first.
  void trackFromClamps(const std::vector<double>& radii);
  // A track from a point on the harness (not a clamp) along `dir`, e.g. into a branch a track
  // passed by. The first centre is fitted within 1.5 radii of `start`. Returns the track's index,
  // or -1 when it claimed nothing.
  int trackFrom(const Eigen::Vector3d& start, const Eigen::Vector3d& dir, double radius);
  // Gives a track's points back (they keep no owner); the track stays, without points.
  void release(int track);

  const std::vector<RopeTrack>& tracks() const { return tracks_; }
  // Per point: the claiming track, -1 for none. Track point lists are filled by finish().
  const std::vector<std::int32_t>& owner() const { return owner_; }
  // Fills every track's `points` from the owners.
  void finish();
  const std::vector<Eigen::Vector3f>& points() const { return points_; }

 private:
  // A track for clamp k from the free points around its body, when its faces showed only another
  // harness passing by.
  void trackNearClamp(std::size_t k, double radius);
  // Steps `track` from `centre` along `dir`; `start_tolerance` bounds the first fit's offset.
  bool grow(RopeTrack& track, Eigen::Vector3d centre, Eigen::Vector3d dir, int start_clamp, double start_offset);

  std::vector<Eigen::Vector3f> points_;
  std::vector<ClampCuttingPlanes> clamps_;
  RopeTrackParams params_;
  std::unique_ptr<NeighbourSearch> search_;
  std::vector<std::int32_t> owner_;
  std::vector<float> residual_;
  std::vector<RopeTrack> tracks_;
};

// The centre of a circle of known `radius` through 2-D points, robustly (Cauchy weights at scale
// `tolerance`), by Gauss-Newton from `start`, kept within `max_offset` of it (a half-seen arc has a
// mirror solution on its outer side). Returns start when fewer than 3 points.
Eigen::Vector2d fitCircleCentre(const std::vector<Eigen::Vector2d>& points, double radius,
                                const Eigen::Vector2d& start, double tolerance, double max_offset,
                                int iterations = 10);

}  // namespace twin
