// The radiance of one sample of a pixel: its camera ray from the pixel, lens and time
// dimensions, then its path.
#pragma once

#include "render/camera_rays.h"
#include "render/integrator.h"
#include "sampling/dimensions.h"
#include "sampling/sample_layout.h"

namespace pmj {

// `samples` is at the sample: `samples.get(dimension, bounce)` returns its 2D points.
// `moving`: the scene's, hoisted out of the pixel loop.
template <class Samples>
glm::vec3 sample_radiance(const SceneView& view, const PathSettings& settings, Samples& samples,
                          int width, int height, int x, int y, bool moving, PixelSampling pixel_sampling) {
  Point2 pixel = pixel_sampling == PixelSampling::box ? samples.get(Dimension::pixel) : Point2{0.5f, 0.5f};
  Point2 lens = view.scene.camera.aperture_radius > 0 ? samples.get(Dimension::lens) : Point2{0.5f, 0.5f};
  // Static scenes draw no time: the dimension stays unused and nothing else shifts.
  float time = moving ? samples.get(Dimension::time).x : 0.0f;
  CameraRay ray = camera_ray(view.scene.camera, float(width) / float(height), (float(x) + pixel.x) / float(width),
                             (float(y) + pixel.y) / float(height), lens, time);
  return trace_path(view, ray.origin, ray.direction, samples, settings, time);
}

}  // namespace pmj
