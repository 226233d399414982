#include "render/scene_lighting.h"

#include <cstdio>

#include "render/environment_file.h"
#include "render/gltf_scene.h"

namespace pmj {

namespace {

std::string rgb_text(glm::vec3 c) {
  char text[96];
  std::snprintf(text, sizeof text, "%.9g,%.9g,%.9g", c.x, c.y, c.z);
  return text;
}

}  // namespace

void light_scene(Scene& scene, const LightingOptions& options, std::vector<std::string>& warnings) {
  if (!options.environment_file.empty())
    scene.environment = read_environment_file(options.environment_file, options.environment_rotate,
                                              options.environment_scale);
  else if (options.environment_constant)
    scene.environment = constant_environment(*options.environment_constant * options.environment_scale,
                                             "constant " + rgb_text(*options.environment_constant * options.environment_scale));
  if (scene.environment && !options.environment_importance && !scene.environment->constant()) {
    scene.environment->importance_sampled = false;
    scene.environment->description += ", sampled uniformly";
  }
  if (scene.lit()) return;
  if (!options.default_light)
    throw SceneError(scene.source + ": the scene has no light (no emissive material, no KHR_lights_punctual light) "
                                    "and none was given (--env, --env-constant)");
  scene.environment = constant_environment(default_environment_radiance,
                                           "default constant " + rgb_text(default_environment_radiance));
  warnings.push_back(scene.source + ": the scene has no light: rendering it under a constant white environment "
                                    "(--env or --env-constant give another; --no-default-light makes this an error)");
}

std::string environment_description(const Scene& scene) {
  return scene.environment ? scene.environment->description : "none";
}

}  // namespace pmj
