// How the properties of a PLY vertex element map to point attributes: which property is x, y, z,
// the colour channels (red/green/blue, diffuse_*, r/g/b), intensity (intensity, scalar_intensity),
// and our integer properties scan/row/col/label/instance. Other properties are carried along and
// skipped.
#pragma once

#include <string>
#include <vector>

#include "twin/core/internal/ply_header.h"

namespace twin::pointio {

struct PlyVertexLayout {
  std::vector<FieldSlot> slots;  // offsets within a record (fixed size) or a staging record
  PointAttributes attributes;
  bool double_coordinates = false;
  bool fixed = true;             // no list properties: records have a constant size
  std::size_t stride = 0;        // bytes of a record (fixed) or of the packed scalars (staging)
  std::vector<int> slot_of_property;  // per vertex property: index into slots, or -1
};

// Throws InputError naming `file` and the header line for missing x/y/z, partial colour or grid
// properties, list or float types where integers are needed, two properties for one attribute.
PlyVertexLayout plyVertexLayout(const PlyElement& vertex, const std::string& file);

// Converts one ascii field of file type `type` into attribute `field` of point k (PLY ascii, and
// PCD ascii for everything but packed rgb). Returns false with `why` (the expected value) if the
// text is not a valid value.
bool storeTextValue(PointField field, ScalarType type, std::string_view text, PointCloud& cloud,
                  std::size_t k, std::string& why);

}  // namespace twin::pointio
