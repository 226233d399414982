// The environment a render is lit by, from the command line: an equirectangular image (EXR
// or Radiance HDR, read through OpenImageIO) or a constant radiance.
#pragma once

#include <string>

#include <glm/glm.hpp>

#include "render/environment.h"

namespace pmj {

// Throws SceneError naming the file and what is wrong with it: unreadable, not an HDR
// format (8-bit images hold display values, not radiance), too large, or a texel that is
// negative or not finite. `rotate_degrees` turns the map about +y; `scale` multiplies it.
Environment read_environment_file(const std::string& path, float rotate_degrees, float scale);

Environment constant_environment(glm::vec3 radiance, const std::string& description);

}  // namespace pmj
