// The renderer against closed forms, and its determinism.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include <tbb/global_control.h>

#include "film/exr_file.h"
#include "film/merge.h"
#include "render/gltf_scene.h"
#include "render/renderer.h"
#include "sampling/sequence_traits.h"
#include "support/gltf_builder.h"
#include "support/sequence_sampling.h"

namespace pmj {
namespace {

struct LoadedScene {
  Scene scene;
  RayTracer tracer;
  Lights lights;
  SceneView view() const { return {scene, tracer, lights}; }
  explicit LoadedScene(Scene s) : scene(std::move(s)), tracer(scene), lights(scene) {}
};

LoadedScene load(const std::string& path) {
  std::vector<std::string> warnings;
  return LoadedScene(load_gltf_scene(path, {}, warnings));
}

// Inside a closed surface of albedo a that emits Le everywhere, every direction sees the
// same radiance: Le (1 + a + ... + a^(D-1)) = Le (1 - a^D) / (1 - a) for paths of at most D
// segments, whatever the tessellation, and Le / (1 - a) without a limit.
class Furnace : public testing::Test {
 protected:
  static constexpr float albedo = 0.5f, emission = 1.0f;
  test::TemporaryDirectory dir{"furnace"};
  std::string path;

  void SetUp() override {
    test::TestCamera camera;
    camera.position = {0, 0, 0};
    camera.yfov = 1.2f;
    path = dir.file("furnace.gltf",
                    test::gltf_json({test::inward_sphere(1.0f, 12, 24, 0)},
                                    {{glm::vec3(albedo), glm::vec3(emission)}}, &camera));
  }

  // Mean and standard error of the image mean over independent renders (seeds 1..64) of a
  // 4x4 image. The spread is taken over renders, not pixels: pixels of one render can share
  // a table or a scramble, so their means need not be independent.
  static std::pair<double, double> mean_over_seeds(const SceneView& view, const std::string& name,
                                                   const PathSettings& settings, uint32_t spp) {
    constexpr int seeds = 64;
    double s = 0, s2 = 0;
    for (int seed = 1; seed <= seeds; ++seed) {
      Film film(4, 4);
      render_pass(view, make_sequence(name, seed), settings, film, spp);
      double v = 0;
      for (const auto& p : film.pixels) v += p.mean().x / double(film.pixels.size());
      s += v, s2 += v * v;
    }
    const double mean = s / seeds;
    return {mean, std::sqrt(std::max(0.0, s2 / seeds - mean * mean) / (seeds - 1))};
  }
};

TEST_F(Furnace, SphereFacesInwards) {
  auto mesh = test::inward_sphere(1.0f, 12, 24, 0);
  for (size_t t = 0; t < mesh.indices.size(); t += 3) {
    glm::vec3 a = mesh.positions[mesh.indices[t]], b = mesh.positions[mesh.indices[t + 1]],
              c = mesh.positions[mesh.indices[t + 2]];
    ASSERT_LT(glm::dot(glm::cross(b - a, c - a), a + b + c), 0.0f) << t;
  }
}

// Every strategy and every sequence converges to the closed form; the tolerance is 4.5
// standard errors of the mean over 64 renders (plus float rounding): with 63 degrees of
// freedom a correct renderer fails one of the 24 noisy cases (BSDF sampling alone has no
// variance here) with probability below 0.1%, and a wrong weight or pdf fails.
TEST_F(Furnace, MatchesTheClosedFormAtFiniteDepth) {
  LoadedScene s = load(path);
  const int depth = 4;
  const double expected = emission * (1 - std::pow(albedo, depth)) / (1 - albedo);
  for (LightStrategy strategy : {LightStrategy::mis, LightStrategy::light_only, LightStrategy::bsdf_only})
    for (const auto& name : test::all_sequence_names()) {
      auto [mean, se] = mean_over_seeds(s.view(), name, {depth, 0, strategy}, 32);
      EXPECT_NEAR(mean, expected, 4.5 * se + 1e-4 * expected)
          << name << ", strategy " << int(strategy) << ", standard error " << se;
    }
}

TEST_F(Furnace, MatchesTheClosedFormWithRussianRoulette) {
  LoadedScene s = load(path);
  const double expected = emission / (1 - albedo);  // a^64 is far below the tolerance
  for (const char* name : {"random", "pmj02", "sobol-owen"}) {
    auto [mean, se] = mean_over_seeds(s.view(), name, {64, 1, LightStrategy::mis}, 128);
    EXPECT_NEAR(mean, expected, 4.5 * se + 1e-4 * expected) << name << ", standard error " << se;
  }
}

// Radiance that overflows is neither accumulated nor lost silently: every such sample is
// counted and the first few are named by (x, y, i) for --debug-sample.
TEST_F(Furnace, NonFiniteRadianceIsCountedNotAccumulated) {
  test::TestCamera camera;
  camera.position = {0, 0, 0};
  // Emission near the float maximum: one bounce's sum overflows to infinity.
  std::string hot = dir.file("hot.gltf", test::gltf_json({test::inward_sphere(1.0f, 12, 24, 0)},
                                                          {{glm::vec3(albedo), glm::vec3(3e38f)}}, &camera));
  LoadedScene s = load(hot);
  Film film(4, 4);
  PassStats stats = render_pass(s.view(), make_sequence("pmj02", 1), {4, 0, LightStrategy::mis}, film, 8);
  EXPECT_EQ(stats.non_finite, 4u * 4u * 8u);
  ASSERT_FALSE(stats.first_non_finite.empty());
  EXPECT_EQ(stats.first_non_finite.front().x, 0);
  EXPECT_EQ(stats.first_non_finite.front().y, 0);
  EXPECT_EQ(stats.first_non_finite.front().index, 0u);
  for (const auto& p : film.pixels) EXPECT_EQ(p.samples(), 0u);
  // The same sample replayed alone is the same non-finite value.
  glm::vec3 replay = render_sample(s.view(), make_sequence("pmj02", 1), {4, 0, LightStrategy::mis}, 4, 4, 0, 0, 0);
  EXPECT_FALSE(std::isfinite(replay.x));
}

bool same_film(const Film& a, const Film& b) { return a.pixels == b.pixels; }

// The same samples give the same bits, whatever the threads and the passes.
TEST_F(Furnace, BitIdenticalAcrossThreadsAndPasses) {
  LoadedScene s = load(path);
  Sequence seq = make_sequence("pmj02", 9);
  PathSettings settings{5, 2, LightStrategy::mis};
  Film one_thread(16, 16), two_threads(16, 16), resumed(16, 16);
  {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
    render_pass(s.view(), seq, settings, one_thread, 64);
  }
  {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 2);
    render_pass(s.view(), seq, settings, two_threads, 64);
    render_pass(s.view(), seq, settings, resumed, 16);
    render_pass(s.view(), seq, settings, resumed, 48);
  }
  EXPECT_TRUE(same_film(one_thread, two_threads));
  EXPECT_TRUE(same_film(one_thread, resumed));
}

// A render written to EXR after 16 samples and resumed from the file to 64 equals the
// render of 64 in one go, bit for bit: the file keeps the exact accumulator state.
TEST_F(Furnace, ResumedFromTheFileEqualsOneShot) {
  LoadedScene s = load(path);
  Sequence seq = make_sequence("sobol-owen", 4);
  PathSettings settings{5, 2, LightStrategy::mis};
  Film one_shot(12, 10), partial(12, 10);
  render_pass(s.view(), seq, settings, one_shot, 64);
  render_pass(s.view(), seq, settings, partial, 16);
  std::string exr = (dir.path() / "partial.exr").string();
  RenderMetadata meta;
  meta.sequence = "sobol-owen", meta.seed = 4, meta.spp = 16;
  write_exr(exr, partial, meta);
  RenderFile file = read_exr_state(exr);
  Film& resumed = file.film;
  ASSERT_EQ(resumed.width, 12);
  ASSERT_EQ(resumed.height, 10);
  EXPECT_TRUE(same_film(resumed, partial));
  render_pass(s.view(), seq, settings, resumed, 48);
  EXPECT_TRUE(same_film(resumed, one_shot));
  EXPECT_EQ(file.metadata, meta);
}

// Renders of disjoint sample ranges, merged in any order, hold the bits of one render of
// their union, for every sequence in its default layout: equal and unequal halves, one
// sample per range, and the inputs reversed.
TEST(MergedRanges, EqualOneRenderBitForBit) {
  LoadedScene s = load(std::string(PMJTRACE_SCENES_DIR) + "/cornell-box.gltf");
  const PathSettings settings{5, 2, LightStrategy::mis};
  constexpr uint32_t spp = 16;
  const std::vector<SampleRanges> splits = {
      {{0, 8}, {8, 8}}, {{0, 3}, {3, 13}}, {{15, 1}, {0, 15}}, [] {
        SampleRanges ones;
        for (uint32_t i = spp; i-- > 0;) ones.push_back({i, 1});  // last index first
        return ones;
      }()};
  for (const std::string& name : test::all_sequence_names()) {
    const Sequence sequence = make_sequence(name, 3);
    const SampleLayout layout{PixelSampling::box, default_pairing(sequence), ScreenSpace::independent};
    auto render = [&](SampleRange range) {
      RenderFile file{Film(8, 6), {}, {}};
      for (PixelSums& p : file.film.pixels) p.next = range.start;
      render_pass(s.view(), sequence, settings, file.film, range.count, layout);
      file.metadata.ranges = {range};
      return file;
    };
    const Film one = render({0, spp}).film;
    for (const SampleRanges& split : splits) {
      std::vector<NamedRender> parts;
      for (const SampleRange& r : split) parts.push_back({format_sample_ranges({r}), render(r)});
      for (bool reversed : {false, true}) {
        if (reversed) std::reverse(parts.begin(), parts.end());
        const RenderFile merged = merge_renders(parts);
        EXPECT_TRUE(same_film(merged.film, one)) << name << " split " << format_sample_ranges(split)
                                                 << (reversed ? " reversed" : "");
        EXPECT_EQ(merged.metadata.ranges, (SampleRanges{{0, spp}}));
        EXPECT_EQ(merged.metadata.spp, double(spp));
      }
    }
  }
}

// With the pixel position fixed at the centre, a pixel sees only what lies under its centre:
// an emitter edge crossing the image leaves pixels fully lit or dark, where the box filter
// gives the edge column the covered fraction.
TEST(PixelSampling, CentreSamplesOnlyThePixelCentre) {
  test::TestCamera camera;
  camera.position = {0, 0, 0};
  camera.yfov = 2 * std::atan(0.5f);  // the image spans [-1, 1] at distance 2
  // An emitter covering x < -0.35 at distance 2: the edge lies inside pixel column 3 of 10.
  test::TestMesh emitter{{{-3, -3, -2}, {-0.35f, -3, -2}, {-0.35f, 3, -2}, {-3, 3, -2}}, {0, 1, 2, 0, 2, 3}, 0, {}};
  test::TemporaryDirectory dir("pixel");
  LoadedScene s = load(dir.file("edge.gltf", test::gltf_json({emitter}, {{glm::vec3(0), glm::vec3(1)}}, &camera)));
  Sequence seq = make_sequence("pmj02", 1);
  Film centre(10, 10), box(10, 10);
  render_pass(s.view(), seq, {1, 0, LightStrategy::mis}, centre, 16, {PixelSampling::centre});
  render_pass(s.view(), seq, {1, 0, LightStrategy::mis}, box, 16, {PixelSampling::box});
  for (int y = 0; y < 10; ++y)
    for (int x = 0; x < 10; ++x) {
      // Pixel x covers image x in [-1 + 0.2 x, -0.8 + 0.2 x]; its centre is lit when < -0.35.
      double lit = -0.9 + 0.2 * x < -0.35 ? 1.0 : 0.0;
      EXPECT_EQ(centre.at(x, y).mean().x, lit) << x << ", " << y;
    }
  // The box filter's edge pixel (column 3, covering [-0.4, -0.2]) is a quarter lit.
  EXPECT_GT(box.at(3, 5).mean().x, 0.1);
  EXPECT_LT(box.at(3, 5).mean().x, 0.4);
  EXPECT_EQ(centre.at(3, 5).mean().x, 0.0);
}

// Thin lens: a point at depth Z with the lens focused at F images to a uniform disk whose
// radius, on the plane of focus, is A |Z - F| / Z for aperture radius A. In pixels of an
// image H high with vertical field of view y: A |Z - F| / (Z F) / tan(y / 2) * H / 2.
TEST(DepthOfField, PointEmitterImagesToTheCircleOfConfusion) {
  const float aperture = 0.1f, focus = 2.0f, depth = 4.0f, half = 0.01f;
  const int size = 96;
  test::TestCamera camera;
  camera.position = {0, 0, 0};
  camera.yfov = 2 * std::atan(0.1f);
  camera.aperture_radius = aperture;
  camera.focus_distance = focus;
  // A small square emitter on the axis, facing the camera (+z).
  test::TestMesh emitter{{{-half, -half, -depth}, {half, -half, -depth}, {half, half, -depth}, {-half, half, -depth}},
                         {0, 1, 2, 0, 2, 3}, 0, {}};
  test::TemporaryDirectory dir("dof");
  LoadedScene s = load(dir.file("dof.gltf", test::gltf_json({emitter}, {{glm::vec3(0), glm::vec3(1)}}, &camera)));
  Film film(size, size);
  const int spp = 256;
  render_pass(s.view(), make_sequence("pmj02", 1), {1, 0, LightStrategy::mis}, film, spp);

  const double pixels_per_tan = size / 2 / 0.1;
  const double radius = aperture * std::abs(depth - focus) / (depth * focus) * pixels_per_tan;
  const double square = 2 * half / depth * pixels_per_tan;  // the emitter's own image, a side
  // Image moments about the centre, taking each pixel at its centre.
  double total = 0, cx = 0, cy = 0, r2 = 0, r4 = 0, outside = 0;
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) {
      double v = film.at(x, y).mean().x, dx = x + 0.5 - size / 2.0, dy = y + 0.5 - size / 2.0;
      double d2 = dx * dx + dy * dy;
      total += v, cx += v * dx, cy += v * dy, r2 += v * d2, r4 += v * d2 * d2;
      if (std::sqrt(d2) > radius + square + 1.5) outside += v;
    }
  cx /= total, cy /= total, r2 /= total, r4 /= total;
  // Each sample that sees the emitter adds 1/spp to a pixel: the image holds total * spp
  // hits, whose spread gives the standard errors (at most that of independent hits).
  const double hits = total * spp;
  const double se_centre = std::sqrt(r2 / 2 / hits), se_r2 = std::sqrt((r4 - r2 * r2) / hits);
  // A uniform disk has E[r^2] = R^2 / 2; the emitter's square adds side^2 / 6 and taking
  // pixels at their centres 1/6 (Sheppard's correction).
  double expected_r2 = radius * radius / 2 + square * square / 6 + 1.0 / 6;
  EXPECT_NEAR(r2, expected_r2, 4 * se_r2) << "radius " << std::sqrt(2 * (r2 - expected_r2) + radius * radius)
                                          << " pixels, expected " << radius;
  EXPECT_NEAR(cx, 0.0, 4 * se_centre);
  EXPECT_NEAR(cy, 0.0, 4 * se_centre);
  EXPECT_EQ(outside, 0.0) << "light outside the circle of confusion";
}

// Motion blur: a small emitter sliding d pixels sideways over the shutter smears into a box
// of that length convolved with its own image: the total light is the static emitter's,
// the centroid is the middle of the motion, and the horizontal variance is
// (d^2 + w^2 + 1) / 12 (box, emitter of width w, pixel centres). A camera sliding the other
// way instead gives the same streak.
TEST(MotionBlur, MovingEmitterOrCameraStreaksIntoABox) {
  const float depth = 4.0f, half = 0.02f, travel = 0.6f;
  const int size = 96, spp = 256;
  test::TemporaryDirectory dir("motion");
  struct Moments {
    double total = 0, cx = 0, vx = 0, max_dx = 0;
  };
  enum class Moves { nothing, emitter, camera };
  auto render = [&](Moves moves) {
    test::TestCamera camera;
    camera.position = {0, 0, 0};
    camera.yfov = 2 * std::atan(0.1f);
    camera.shutter_open = 0, camera.shutter_close = 1;
    test::TestMesh emitter{{{-half, -half, 0}, {half, -half, 0}, {half, half, 0}, {-half, half, 0}}, {0, 1, 2, 0, 2, 3}, 0, {}};
    emitter.translation_keys = {{0.0f, glm::vec3(0, 0, -depth)}, {1.0f, glm::vec3(0, 0, -depth)}};
    if (moves == Moves::emitter)
      emitter.translation_keys = {{0.0f, glm::vec3(-travel / 2, 0, -depth)}, {1.0f, glm::vec3(travel / 2, 0, -depth)}};
    if (moves == Moves::camera)
      camera.translation_keys = {{0.0f, glm::vec3(travel / 2, 0, 0)}, {1.0f, glm::vec3(-travel / 2, 0, 0)}};
    std::string name = "scene" + std::to_string(int(moves)) + ".gltf";
    LoadedScene s = load(dir.file(name, test::gltf_json({emitter}, {{glm::vec3(0), glm::vec3(1)}}, &camera)));
    EXPECT_EQ(s.scene.moving(), moves != Moves::nothing);
    Film film(size, size);
    render_pass(s.view(), make_sequence("pmj02", 2), {1, 0, LightStrategy::mis}, film, spp);
    Moments m;
    for (int y = 0; y < size; ++y)
      for (int x = 0; x < size; ++x) {
        double v = film.at(x, y).mean().x, dx = x + 0.5 - size / 2.0;
        m.total += v, m.cx += v * dx, m.vx += v * dx * dx;
        if (v > 0) m.max_dx = std::max(m.max_dx, std::abs(dx));
      }
    m.cx /= m.total;
    m.vx = m.vx / m.total - m.cx * m.cx;
    return m;
  };
  Moments still = render(Moves::nothing);
  const double pixels_per_tan = size / 2 / 0.1;
  const double d = travel / depth * pixels_per_tan, w = 2 * half / depth * pixels_per_tan;
  for (Moves moves : {Moves::emitter, Moves::camera}) {
    Moments moving = render(moves);
    const char* what = moves == Moves::emitter ? "moving emitter" : "moving camera";
    // Every hit adds 1/spp: the spread of total * spp hits gives the standard errors.
    const double hits = moving.total * spp;
    EXPECT_NEAR(moving.total, still.total, 4 * still.total / std::sqrt(hits)) << what << ": the streak holds the light";
    EXPECT_NEAR(moving.cx, 0.0, 4 * std::sqrt(moving.vx / hits)) << what;
    double expected = (d * d + w * w + 1) / 12;
    EXPECT_NEAR(moving.vx, expected, 4 * expected * std::sqrt(2.0 / hits))
        << what << ": a streak of " << std::sqrt(12 * moving.vx - w * w - 1) << " pixels, expected " << d;
    EXPECT_LE(moving.max_dx, (d + w) / 2 + 1.5) << what;
  }
}

}  // namespace
}  // namespace pmj
