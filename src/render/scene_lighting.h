// What lights a scene besides its own emitters: an environment named on the command line,
// and, for a scene with no light at all, a default one (as every glTF viewer lights a
// model that brings none).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "render/scene.h"

namespace pmj {

struct LightingOptions {
  std::string environment_file;                   // --env: an equirectangular EXR or HDR
  float environment_rotate = 0;                   // --env-rotate, degrees about +y
  float environment_scale = 1;                    // --env-scale
  std::optional<glm::vec3> environment_constant;  // --env-constant R,G,B
  bool default_light = true;                      // --no-default-light: false
  bool environment_importance = true;             // --env-sampling importance (false: uniform)
};

// The radiance of the default environment, and of the one a scene with no light gets.
constexpr glm::vec3 default_environment_radiance{1.0f};

// Gives `scene` the environment the options name. A scene that is still unlit gets the
// default constant white environment and a warning, or, without a default light, a
// SceneError naming the file.
void light_scene(Scene& scene, const LightingOptions& options, std::vector<std::string>& warnings);

// What lights the scene from afar, as stored in a render's metadata: "none", or the
// environment's description.
std::string environment_description(const Scene& scene);

}  // namespace pmj
