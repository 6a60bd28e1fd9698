#include "reconstruction/clamp_rope_tracking.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "reconstruction/neighbour_search.h"

namespace twin {
namespace {

struct Slab {
  std::vector<std::uint32_t> index;
  std::vector<Eigen::Vector2d> across;  // coordinates in the plane across the track
  double mean_t = 0.0;
};

// The points with 0 < t <= length ahead of `centre` along `dir`, within `lateral` of the line.
Slab slabAhead(const NeighbourSearch& search, const Eigen::Vector3d& centre, const Eigen::Vector3d& dir,
               const Eigen::Vector3d& e1, const Eigen::Vector3d& e2, double length, double lateral,
               std::vector<Neighbour>& found) {
  Slab s;
  const Eigen::Vector3d mid = centre + 0.5 * length * dir;
  search.radius(mid.cast<float>(), float(std::sqrt(0.25 * length * length + lateral * lateral)), found);
  double sum_t = 0.0;
  for (const Neighbour& f : found) {
    const Eigen::Vector3d v = search.points()[f.index].cast<double>() - centre;
    const double t = v.dot(dir);
    if (t <= 0.0 || t > length) continue;
    const Eigen::Vector2d q(v.dot(e1), v.dot(e2));
    if (q.norm() > lateral) continue;
    s.index.push_back(f.index);
    s.across.push_back(q);
    sum_t += t;
  }
  if (!s.index.empty()) s.mean_t = sum_t / double(s.index.size());
  return s;
}

// Rotates `from` towards `to` by at most `max_angle` (both unit).
Eigen::Vector3d limitTurn(const Eigen::Vector3d& from, const Eigen::Vector3d& to, double max_angle) {
  const double c = std::clamp(from.dot(to), -1.0, 1.0);
  const double angle = std::acos(c);
  if (angle <= max_angle) return to;
  Eigen::Vector3d axis = from.cross(to);
  if (axis.norm() < 1e-12) axis = from.unitOrthogonal();
  return Eigen::AngleAxisd(max_angle, axis.normalized()) * from;
}

// Whether the track has entered a clamp (another one, or its own again from the other side after
// going around) the way a harness does: through a mounting surface, near the bore axis, running
// along it. A harness passing by a clamp is not held by it. Records the end.
bool arrivedAt(const std::vector<ClampCuttingPlanes>& clamps, int start, const Eigen::Vector3d& centre,
               const Eigen::Vector3d& previous, RopeTrack& track) {
  const double r = track.radius_m;
  const Eigen::Vector3d step = centre - previous;
  for (std::size_t j = 0; j < clamps.size(); ++j) {
    if (int(j) == start && track.length_m < 4.0 * r) continue;
    const ClampCuttingPlanes& c = clamps[j];
    const Eigen::Vector3d q = c.T_clamp_world * centre;
    if (q.x() < c.body.min().x() - r || q.x() > c.body.max().x() + r) continue;
    if (std::hypot(q.y(), q.z()) > 1.5 * r) continue;
    const Eigen::Vector3d axis = c.T_world_clamp.linear().col(0);
    if (step.norm() > 1e-9 && std::abs(axis.dot(step.normalized())) < 0.7) continue;
    track.end = RopeTrack::End::kClamp;
    track.end_clamp = int(j);
    track.end_face = c.side(previous) < 0 ? -1 : 1;
    return true;
  }
  return false;
}

// The earlier track whose centerline passes within half the smaller radius of `centre`,
// running parallel to `dir` (|cos| >= 0.8) there; -1 if none.
int runsAlong(const std::vector<RopeTrack>& tracks, std::size_t before, const Eigen::Vector3d& centre,
              const Eigen::Vector3d& dir, double radius) {
  for (std::size_t t = 0; t < before; ++t) {
    if (tracks[t].released) continue;
    const std::vector<Eigen::Vector3d>& line = tracks[t].centerline;
    // Two fits of one tube agree to a fraction of its radius; touching tubes are a radius sum apart.
    const double reach = 0.5 * std::min(radius, tracks[t].radius_m);
    for (std::size_t k = 1; k < line.size(); ++k) {
      if ((line[k] - centre).squaredNorm() > reach * reach) continue;
      const Eigen::Vector3d seg = line[k] - line[k - 1];
      if (seg.norm() < 1e-9) continue;
      if (std::abs(seg.normalized().dot(dir)) >= 0.8) return int(t);
    }
  }
  return -1;
}

}  // namespace

Eigen::Vector2d fitCircleCentre(const std::vector<Eigen::Vector2d>& points, double radius, const Eigen::Vector2d& start,
                                double tolerance, double max_offset, int iterations) {
  if (points.size() < 3) return start;
  Eigen::Vector2d c = start;
  for (int it = 0; it < iterations; ++it) {
    Eigen::Matrix2d H = Eigen::Matrix2d::Zero();
    Eigen::Vector2d g = Eigen::Vector2d::Zero();
    for (const Eigen::Vector2d& q : points) {
      const Eigen::Vector2d d = q - c;
      const double n = d.norm();
      if (n < 1e-9) continue;
      const double e = n - radius;
      const Eigen::Vector2d J = -d / n;  // d e / d c
      const double w = 1.0 / (1.0 + (e / tolerance) * (e / tolerance));  // Cauchy
      H += w * J * J.transpose();
      g += w * J * e;
    }
    H += 1e-9 * Eigen::Matrix2d::Identity();
    const Eigen::Vector2d step = -H.ldlt().solve(g);
    c += step;
    if ((c - start).norm() > max_offset) c = start + max_offset * (c - start).normalized();
    if (step.norm() < 1e-6) break;
  }
  return c;
}

RopeTracker::RopeTracker(std::vector<Eigen::Vector3f> points, std::vector<ClampCuttingPlanes> clamps,
                         const RopeTrackParams& params)
    : points_(std::move(points)), clamps_(std::move(clamps)), params_(params) {
  owner_.assign(points_.size(), -1);
  residual_.assign(points_.size(), 0.0f);
  if (!points_.empty()) search_ = std::make_unique<NeighbourSearch>(points_);
}

RopeTracker::~RopeTracker() = default;

bool RopeTracker::grow(RopeTrack& track, Eigen::Vector3d centre, Eigen::Vector3d dir, int start_clamp,
                       double start_offset) {
  const double r = track.radius_m;
  const double three_sigma = 3.0 * params_.noise_sigma_m;
  const double slab = params_.slab_factor * r;
  const double lateral = params_.search_factor * r + three_sigma;
  const double claim = claimBand(params_, r);
  // A harness bends no tighter than its minimum bend radius: per step of length l the direction
  // turns by at most l / R_bend, and the centre leaves the straight line by at most the sagitta
  // of that bend over the slab plus the noise. A track over or along another harness is then not
  // pulled onto it.
  const double bend_radius = params_.min_bend_radius_factor * r;
  const double sigma = params_.noise_sigma_m;
  const auto id = std::int32_t(tracks_.size());  // the index it will get
  // Out of a clamp, the first start_check_factor radii are claimed only once the start is judged:
  // a face that another harness passes across (rather than its own harness leaving the bore) gives
  // a track whose first points are mostly that harness's, already claimed.
  const double start_length = params_.start_check_factor * r;
  std::vector<std::pair<std::uint32_t, float>> pending;
  std::size_t pending_taken = 0;
  // Claims since the first of the current run of steps off the tube (below).
  struct Claim {
    std::uint32_t point;
    std::int32_t owner;
    float residual;
  };
  std::vector<Claim> off_claims;
  auto claim_point = [&](std::uint32_t q, float e) {
    if (owner_[q] < 0 || e < residual_[q]) {
      off_claims.push_back({q, owner_[q], residual_[q]});
      owner_[q] = id;
      residual_[q] = e;
    }
  };
  // Off the tube: a step whose claimed points fit the tube with an RMS residual above
  // off_tube_rms_factor times the median of the track's steps so far. A track that loses its
  // harness where it rests on a thicker one bends onto the other's surface, within its bend limit:
  // points of it lie in the claim band, but fit the circle of this radius badly.
  std::vector<double> step_rms;
  std::size_t off_steps = 0, off_centreline = 0;
  auto usual_rms = [&]() {
    std::vector<double> sorted = step_rms;
    std::nth_element(sorted.begin(), sorted.begin() + std::ptrdiff_t(sorted.size() / 2), sorted.end());
    return std::max(sorted[sorted.size() / 2], 0.25 * sigma);
  };
  bool judging = start_clamp >= 0;
  // Ends the judging: true when the start is this clamp's own harness (its points are claimed),
  // false when the track rides another harness (marked so, nothing claimed).
  auto settle_start = [&]() {
    judging = false;
    const bool rides = 2 * pending_taken > pending.size() && track.end != RopeTrack::End::kTrack;
    if (rides) {
      track.end = RopeTrack::End::kRides;
      return false;
    }
    for (const auto& [q, e] : pending) claim_point(q, e);
    pending.clear();
    return true;
  };
  std::vector<Neighbour> found;
  double gap = 0.0;
  bool started = false;
  int along_track = -1, along_steps = 0;
  track.centerline.push_back(centre);
  auto skip = [&]() {  // no harness ahead: cross an occlusion straight ahead, up to max_gap
    gap += slab;
    const Eigen::Vector3d previous = centre;
    centre += slab * dir;
    track.length_m += slab;
    return gap > params_.max_gap_m || arrivedAt(clamps_, start_clamp, centre, previous, track);
  };
  while (track.length_m < params_.max_length_m) {
    const Eigen::Vector3d e1 = dir.unitOrthogonal(), e2 = dir.cross(e1);
    const Slab s = slabAhead(*search_, centre, dir, e1, e2, slab, lateral, found);
    if (s.index.size() < params_.min_points) {
      // Also before the first fit: the harness may be hidden right at the clamp.
      if (skip()) break;
      continue;
    }
    const double bend_offset = s.mean_t * std::tan(std::min(s.mean_t / bend_radius, 0.5 * std::numbers::pi)) + sigma;
    const double max_offset = started ? std::min(r, bend_offset) : start_offset;
    const Eigen::Vector2d c = fitCircleCentre(s.across, r, Eigen::Vector2d::Zero(), claim, max_offset);
    std::vector<std::uint32_t> mine;
    std::vector<float> residual;
    for (std::size_t m = 0; m < s.index.size(); ++m) {
      const double e = std::abs((s.across[m] - c).norm() - r);
      if (e > claim) continue;
      mine.push_back(s.index[m]);
      residual.push_back(float(e));
    }
    if (mine.size() < params_.min_points / 2) {
      if (skip()) break;  // points ahead, but not on this harness's surface
      continue;
    }
    double rms = 0.0;
    for (float e : residual) rms += double(e) * double(e);
    rms = std::sqrt(rms / double(residual.size()));
    bool off = false;
    if (!judging && step_rms.size() >= params_.off_tube_steps) off = rms > params_.off_tube_rms_factor * usual_rms();
    if (off) {
      if (off_steps++ == 0) {
        off_claims.clear();
        off_centreline = track.centerline.size();
      }
    } else {
      off_steps = 0;
      off_claims.clear();
      if (!judging) step_rms.push_back(rms);
    }
    started = true;
    gap = 0.0;
    // A point goes to the track whose tube surface it fits best: a crossing harness keeps its own.
    for (std::size_t m = 0; m < mine.size(); ++m) {
      if (judging) {
        pending.emplace_back(mine[m], residual[m]);
        if (owner_[mine[m]] >= 0) ++pending_taken;
      } else {
        claim_point(mine[m], residual[m]);
      }
    }
    const Eigen::Vector3d next = centre + s.mean_t * dir + c.x() * e1 + c.y() * e2;
    const Eigen::Vector3d step = next - centre;
    if (step.norm() > 1e-9) dir = limitTurn(dir, step.normalized(), step.norm() / bend_radius);
    track.length_m += step.norm();
    const Eigen::Vector3d previous = centre;
    centre = next;
    track.centerline.push_back(centre);
    if (arrivedAt(clamps_, start_clamp, centre, previous, track)) break;
    if (judging && track.length_m >= start_length && !settle_start()) return false;
    // Running along the same earlier track for a few steps: the same harness (harnesses of
    // other radii that merely cross need longer, as simulated ones may pass through each other).
    const int along = runsAlong(tracks_, tracks_.size(), centre, dir, r);
    along_steps = along >= 0 && along == along_track ? along_steps + 1 : (along >= 0 ? 1 : 0);
    along_track = along;
    if (along >= 0) {
      const double r_other = tracks_[std::size_t(along)].radius_m;
      const bool same_size = std::abs(r_other - r) <= 0.25 * std::max(r, r_other);
      if (along_steps >= (same_size ? 2 : 4)) {
        track.end = RopeTrack::End::kTrack;
        track.end_track = along;
        break;
      }
    }
  }
  if (judging && !settle_start()) return false;
  // Lost its harness after a run of steps off the tube that nothing followed: those steps were
  // on another surface. (A run that ends on the tube again was a crossing, and stands.)
  if (track.end == RopeTrack::End::kOpen && off_steps >= params_.off_tube_steps && off_centreline >= 2) {
    // Its harness went on for a while past the last step on the tube, straight ahead: a point
    // that lies on the tube of that extension, as closely as a step on the tube fits (within
    // off_tube_rms_factor of the usual residual), is still the harness's own.
    const Eigen::Vector3d a = track.centerline[off_centreline - 1];
    const Eigen::Vector3d d = (a - track.centerline[off_centreline - 2]).normalized();
    const double fit = params_.off_tube_rms_factor * usual_rms();
    const double ahead = params_.off_tube_keep_ahead_factor * r;
    for (const Claim& c : off_claims) {
      if (owner_[c.point] != id) continue;
      const Eigen::Vector3d v = points_[c.point].cast<double>() - a;
      const double t = v.dot(d);
      if (d.allFinite() && t >= 0.0 && t <= ahead && std::abs((v - t * d).norm() - r) <= fit) continue;
      track.rode_points.push_back(c.point);
    }
    std::sort(track.rode_points.begin(), track.rode_points.end());
    track.rode_points.erase(std::unique(track.rode_points.begin(), track.rode_points.end()), track.rode_points.end());
    track.rode_from = off_centreline;
  }
  return started;
}

void RopeTracker::trackFromClamps(const std::vector<double>& radii) {
  if (!search_) return;
  std::vector<std::size_t> rode;
  for (std::size_t k = 0; k < clamps_.size(); ++k) {
    for (const int face : {-1, 1}) {
      const CuttingPlane& plane = face < 0 ? clamps_[k].lower : clamps_[k].upper;
      RopeTrack track;
      track.clamp = int(k);
      track.face = face;
      track.radius_m = radii[k];
      // Out of the bore the harness is coaxial with the clamp: the first centre stays near it.
      const bool started = grow(track, plane.point, plane.normal, int(k), 0.5 * radii[k]);
      // Both faces may ride: the clamp is looked at once.
      if (track.end == RopeTrack::End::kRides && (rode.empty() || rode.back() != k)) rode.push_back(k);
      // A surface whose harness is already traced ahead still tells which harness it holds.
      if (started || track.end == RopeTrack::End::kTrack) tracks_.push_back(std::move(track));
    }
  }
  // A clamp whose face only showed another harness passing by, and that holds no track of its own:
  // its harness bends out of the bore at once or is hidden next to the clamp. It is picked up
  // where it shows, among the points no track claimed around the clamp.
  for (std::size_t k : rode) {
    bool held = false;
    for (const RopeTrack& t : tracks_) {
      held = held || t.clamp == int(k) || (t.end == RopeTrack::End::kClamp && t.end_clamp == int(k));
    }
    if (!held) trackNearClamp(k, radii[k]);
  }
}

void RopeTracker::trackNearClamp(std::size_t k, double radius) {
  const ClampCuttingPlanes& c = clamps_[k];
  const Eigen::Vector3d centre = c.T_world_clamp.translation();
  const double reach = 0.5 * c.body.diagonal().norm() + params_.near_clamp_factor * radius;
  std::vector<Neighbour> found;
  search_->radius(centre.cast<float>(), float(reach), found);
  // The free point nearest the clamp outside its body, and the free points within two radii of it.
  std::int64_t nearest = -1;
  double nearest_d = reach;
  for (const Neighbour& f : found) {
    const Eigen::Vector3d p = points_[f.index].cast<double>();
    if (owner_[f.index] >= 0 || c.insideBody(p, 0.5 * radius)) continue;
    const double d = (p - centre).norm();
    if (d < nearest_d || (d == nearest_d && std::int64_t(f.index) < nearest)) {
      nearest_d = d;
      nearest = std::int64_t(f.index);
    }
  }
  if (nearest < 0) return;
  const Eigen::Vector3d p0 = points_[std::size_t(nearest)].cast<double>();
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  std::size_t count = 0;
  for (const Neighbour& f : found) {
    const Eigen::Vector3d p = points_[f.index].cast<double>();
    if (owner_[f.index] >= 0 || (p - p0).norm() > 2.0 * radius) continue;
    mean += p;
    ++count;
  }
  if (count < params_.min_points) return;
  mean /= double(count);
  // The harness leaves the clamp: from the clamp towards where its first points lie.
  const Eigen::Vector3d dir = mean - centre;
  if (dir.norm() < 1e-9) return;
  const int t = trackFrom(mean - dir.normalized() * radius, dir.normalized(), radius);
  if (t < 0) return;
  tracks_[std::size_t(t)].clamp = int(k);
  tracks_[std::size_t(t)].face = c.side(mean) < 0 ? -1 : 1;
}

int RopeTracker::trackFrom(const Eigen::Vector3d& start, const Eigen::Vector3d& dir, double radius) {
  if (!search_) return -1;
  RopeTrack track;
  track.radius_m = radius;
  // Start a little behind the given surface point so that its slab holds it.
  if (!grow(track, start - 0.5 * params_.slab_factor * radius * dir, dir.normalized(), -1, 1.5 * radius)) return -1;
  tracks_.push_back(std::move(track));
  return int(tracks_.size()) - 1;
}

void RopeTracker::release(int track) {
  tracks_[std::size_t(track)].released = true;
  for (std::int32_t& o : owner_) {
    if (o == track) o = -1;
  }
}

void RopeTracker::finish() {
  for (RopeTrack& t : tracks_) t.points.clear();
  for (std::size_t q = 0; q < points_.size(); ++q) {
    if (owner_[q] >= 0) tracks_[std::size_t(owner_[q])].points.push_back(std::uint32_t(q));
  }
}

}  // namespace twin
