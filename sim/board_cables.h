// Cables laid on an assembly board (cable-description-before-after, Sec. 3: connectors placed in
// receptors, cables routed through holders): each cable rests on the board along a smooth route
// through its waypoints and ends in a connector box at each end. Cables are laid in list order, so
// where two cross the later one lies on top: it rises over the earlier one with a smooth bump
// (flat over the contact, raised-cosine ramps), which is what hides part of the lower cable from a
// camera above. The truth is the centerline between the connector faces.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "sim/virtual_scanner.h"
#include "twin/core/mesh.h"
#include "twin/core/point_cloud.h"

namespace twin::sim {

struct BoardCableSpec {
  std::string name;
  double radius_m = 0.0013;
  double board_z = 0.0;  // top of the board under the cable (m, world z)
  std::vector<Eigen::Vector2d> route;  // world x, y waypoints; the first and last are the connector faces
  ScanMaterial material{{30, 60, 200}, 0.5};
  // Connector at each end: length along the cable, width, height (m); zero length: no connector.
  Eigen::Vector3d connector_size{0.014, 0.010, 0.008};
  Rgb8 connector_color{45, 45, 50};
  long line = 0;
};

struct BoardCableParams {
  double sample_spacing_m = 0.0005;  // truth centerline spacing
  double crossing_ramp_m = 0.010;    // length of each ramp up to and down from a crossing
  double crossing_gap_m = 0.0001;    // air between two crossing cables
  int tube_segments = 20;
};

struct BoardCable {
  std::string name;
  Rgb8 color{0, 0, 0};
  double radius_m = 0.0;
  std::vector<Eigen::Vector3d> centerline;  // world, between the connector faces
  double length_m = 0.0;
  int crossings_over = 0;  // earlier cables this one rises over
  Mesh mesh;               // the tube (reaching 1 mm into the connectors)
  Mesh connectors;         // both connector boxes
};

// Lays the cables in order. Throws std::invalid_argument for a route of fewer than 2 waypoints.
std::vector<BoardCable> layBoardCables(const std::vector<BoardCableSpec>& specs, const BoardCableParams& params = {});

// What the camera sees of the cables: tubes (label static harness, instance = cable index) and
// connectors (environment, instance 1000 + cable index).
std::vector<ScanSurface> boardCableSurfaces(const std::vector<BoardCable>& cables,
                                            const std::vector<BoardCableSpec>& specs);

}  // namespace twin::sim
