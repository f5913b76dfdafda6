#pragma once
// The tool tag as a rigid object for pose labels (BOP's model frame): the plate's box geom, origin
// at the box's centre (the centre of its 3D bounding box), axes the geom's (x the tag's right, y its
// top, z out of the textured face: sim/tag_geometry.hpp), size its full extent.
#include <string>

#include "app/infra/json_util.hpp"
#include "sim/world.hpp"

namespace sm7::app {

// {"geom", "position_mm" (the box's centre in the world), "R_WM" (3 x 3, rows: takes model vectors
// into the world), "size_mm" ([x, y, z] full extent)} in the world's current state.
Json tag_model_json(const sim::World& world, const std::string& geom_name);

}  // namespace sm7::app
