// Approximate convex decomposition of closed meshes (robot links, clamps, fixtures) into convex
// pieces, for rope contact in Bullet. Bullet's soft bodies collide with rigid shapes through a
// signed-distance field that only convex shapes provide; against triangle meshes the rope hovers
// centimetres off (LIBRARY_NOTES, "Bullet soft-body ropes"). So every collider becomes a set of
// convex hulls.
//
// Method (a small relative of hierarchical approximate convex decomposition): each connected
// component of the mesh is decomposed on its own, in its principal-axes frame; a region box starts as the whole bounding box. The region's piece is the
// convex hull of the mesh clipped to the box (clipped triangle polygons plus the box corners that lie
// inside the solid). Its concavity is 1 - V_solid / V_hull, where V_solid is measured on an inside/
// outside voxel grid (winding number along the grid's columns, so that overlapping closed shells,
// as in meshes appended from primitives, count as one solid). The piece with the largest excess volume
// V_hull - V_solid is split by the axis-aligned plane (3 axes x 3 positions tried) that gives the
// smallest total hull volume, until every piece is convex enough or max_pieces is reached.
// The union of the pieces covers the mesh: every point of the solid lies in some piece.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "twin/core/mesh.h"

namespace twin::sim {

struct ConvexPiecesParams {
  int max_pieces = 24;                // per connected component
  double max_concavity = 0.08;       // accepted 1 - V_solid / V_hull of one piece
  int voxels_along_longest = 48;     // resolution of the voxel grid that measures V_solid
  double min_piece_fraction = 0.005;  // pieces with less of the mesh volume are not split further
};

struct ConvexPiece {
  Mesh hull;                 // closed convex hull, CCW outward, in the frame of the input mesh
  double hull_volume = 0.0;  // m^3
  double solid_volume = 0.0;  // m^3 of the mesh inside this piece's region (voxel estimate)
};

struct ConvexPiecesResult {
  std::vector<ConvexPiece> pieces;
  double mesh_volume = 0.0;      // signedVolume() of the input (overlapping shells count twice)
  double hull_volume_sum = 0.0;  // sum of the pieces' hull volumes
  double max_concavity = 0.0;    // worst piece above min_piece_fraction
  int splits = 0;
  bool reached_max_pieces = false;
};

// Throws std::invalid_argument for an empty mesh, non-finite vertices or out-of-range indices
// (programming errors: meshes are validated where they are read). Open or inside-out meshes still
// give pieces that cover their vertices, only the concavity estimate is meaningless for them.
ConvexPiecesResult convexPieces(const Mesh& mesh, const ConvexPiecesParams& params = {});

// The convex hull of a point set as a closed mesh with outward CCW triangles (empty for fewer
// than 4 points in general position). Bullet's hull computer (Preparata-Hong) rounds the points to
// a grid of 10216 steps per axis of their bounding box, so the hull is exact to about 1e-4 of the
// extent (0.1 mm on a 1 m link, well inside the contact margin).
Mesh convexHullMesh(const std::vector<Eigen::Vector3d>& points);

}  // namespace twin::sim
