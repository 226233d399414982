// Adaptive sampling: which pixels get samples, and an adaptive render's invariants.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <tbb/global_control.h>

#include "render/adaptive.h"
#include "render/gltf_scene.h"
#include "support/gltf_builder.h"

namespace pmj {
namespace {

// A film of w x h pixels, each with n samples split evenly, class A's all `a` and B's all `b`.
Film film_of(int w, int h, uint32_t n, double a, double b) {
  Film film(w, h);
  for (PixelSums& p : film.pixels) {
    for (uint32_t i = 0; i < n; ++i) p.add(i < n / 2 ? 0 : 1, glm::vec3(float(i < n / 2 ? a : b)));
    p.next = n;
  }
  return film;
}

TEST(AdaptiveErrors, AreTheNormalisedHalfBufferDifference) {
  // I = 0.3 per channel, A = 0.2: |I - A| summed is 0.3; brightness 0.9.
  Film film = film_of(1, 1, 8, 0.2, 0.4);
  EXPECT_NEAR(adaptive_errors(film, 0)[0], 0.3 / (1e-4 + std::sqrt(0.9)), 1e-6);
  // Above a brightness of 1 the square root still holds (Cycles divides by b there).
  Film bright = film_of(1, 1, 8, 2.0, 4.0);
  EXPECT_NEAR(adaptive_errors(bright, 0)[0], 3.0 / (1e-4 + std::sqrt(9.0)), 1e-6);
  EXPECT_TRUE(std::isinf(adaptive_errors(film_of(1, 1, 1, 0.2, 0.4), 0)[0]));  // class B empty
}

// A pixel of n samples (n a multiple of 4) whose sample variance is `variance` per channel,
// with class means a and b: each class's samples alternate its mean plus and minus a spread
// d, the class separation supplying the rest of the variance.
PixelSums pixel_of(uint32_t n, double a, double b, double variance) {
  const double separation = (a - b) / 2, d2 = variance * (n - 1) / n - separation * separation;
  EXPECT_GE(d2, 0.0) << "the class means alone have more variance than asked for";
  const double d = std::sqrt(std::max(d2, 0.0));
  PixelSums p;
  for (uint32_t i = 0; i < n; ++i) {
    const double mean = i < n / 2 ? a : b;
    p.add(i < n / 2 ? 0 : 1, glm::vec3(float(i % 2 ? mean - d : mean + d)));
  }
  p.next = n;
  return p;
}

// The least-squares rule's error is the standard deviation of the pixel's mean over the
// square root of its count, the variance of the mean being the independent estimate (sample
// variance over n) scaled by the window's gain (the classes' estimate over the independent
// one, both summed over the window).
TEST(AdaptiveErrors, LeastSquaresScalesThePixelsOwnNoiseByTheWindowsGain) {
  Film one(1, 1);
  one.pixels[0] = pixel_of(8, 0.2, 0.4, 0.05);
  // Alone, the gain is its own: the error is the class difference, (0.1^2 * 3)^(1/2), over sqrt(8).
  EXPECT_NEAR(adaptive_errors(one, 0, AdaptiveRule::least_squares)[0], std::sqrt(0.03) / std::sqrt(8.0), 1e-6);

  // Every pixel has the same gain, and the centre 16x the others' variance: its error is 4x
  // theirs. A pixel whose classes agree by chance keeps the error its window's gain gives it.
  Film film(3, 3);
  for (PixelSums& p : film.pixels) p = pixel_of(16, 0.45, 0.55, 0.01);
  film.at(1, 1) = pixel_of(16, 0.3, 0.7, 0.16);
  film.at(2, 2) = pixel_of(16, 0.5, 0.5, 0.01);  // no class difference
  const std::vector<float> e = adaptive_errors(film, 1, AdaptiveRule::least_squares);
  EXPECT_NEAR(e[4] / e[0], 4.0, 0.1);
  EXPECT_GT(e[8], 0.5 * e[0]);
  EXPECT_EQ(adaptive_errors(film, 0, AdaptiveRule::least_squares)[8], 0.0f);
  // A constant pixel (no variance) is converged whatever its window.
  film.at(0, 0) = pixel_of(16, 0.5, 0.5, 0.0);
  EXPECT_EQ(adaptive_errors(film, 1, AdaptiveRule::least_squares)[0], 0.0f);
}

// Both rules' windows, of any radius and clipped at the image's edges, against sums taken
// pixel by pixel (the rules sum along rows, then columns).
TEST(AdaptiveErrors, WindowsOfAnyRadiusHoldTheirPixels) {
  constexpr int w = 7, h = 5;
  Film film(w, h);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0.1, 1.0);
  for (PixelSums& p : film.pixels) {
    const double a = u(rng), b = u(rng);
    p = pixel_of(8, a, b, (a - b) * (a - b) / 4 * 8 / 7 + 0.1 * u(rng));
  }
  for (int r : {1, 2, 4}) {
    const std::vector<float> own = adaptive_errors(film, 0), relative = adaptive_errors(film, r),
                             least_squares = adaptive_errors(film, r, AdaptiveRule::least_squares);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        double own_sum = 0, classes = 0, independent = 0;
        int n = 0;
        for (int v = std::max(0, y - r); v <= std::min(h - 1, y + r); ++v)
          for (int c = std::max(0, x - r); c <= std::min(w - 1, x + r); ++c, ++n) {
            const PixelSums& q = film.at(c, v);
            own_sum += own[size_t(v) * w + c];
            const glm::dvec3 d = q.mean() - q.class_mean(0);
            classes += glm::dot(d, d);
            const glm::dvec3 m = q.mean(), spread = (q.squares() / 8.0 - m * m) * (8.0 / 7.0);
            independent += (spread.x + spread.y + spread.z) / 8;
          }
        const size_t i = size_t(y) * w + x;
        EXPECT_NEAR(relative[i], std::max(double(own[i]), own_sum / n), 1e-6) << x << "," << y << " r " << r;
        const glm::dvec3 m = film.pixels[i].mean(), spread = (film.pixels[i].squares() / 8.0 - m * m) * (8.0 / 7.0);
        const double expected = std::sqrt(classes / independent * (spread.x + spread.y + spread.z) / 8 / 8);
        EXPECT_NEAR(least_squares[i], expected, 1e-6 * expected) << x << "," << y << " r " << r;
      }
  }
}

// The least-squares rule gives each pixel samples in proportion to its noise. Two halves of
// a film draw independent normal samples (the classes by the PMJ rule), one with 4x the
// other's standard deviation. The rule's stopping is scale-free: the noisy half stops where
// the calm half would with a threshold 4x lower, so its counts are 4x as large, up to the
// count grid (a pass adds a quarter: a factor 1.25 each way) and the 3x3 pooling and
// dilation across the seam, which the measurement leaves out. The relative rule, on the same
// film (both halves of mean 1), stops where sigma / sqrt(n) falls below a fixed bar: counts in
// proportion to sigma^2, 16x (tested alongside), more than the least squared error wants.
TEST(AdaptiveAllocation, LeastSquaresSamplesInProportionToNoise) {
  auto simulate = [](AdaptiveRule rule, double threshold) {
    constexpr int w = 64, h = 32;
    Film film(w, h);
    const AdaptiveSettings s{threshold, 16, 1u << 14, 1, rule};
    std::mt19937_64 rng(5);
    std::normal_distribution<double> normal(0.0, 1.0);
    std::vector<float> errors;
    for (;;) {
      if (errors.empty()) errors = adaptive_errors(film, s.pool_radius, s.rule);
      std::vector<uint32_t> counts = next_pass_counts(film, errors, s);
      bool any = false;
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
          PixelSums& p = film.at(x, y);
          const double sigma = x < w / 2 ? 0.05 : 0.2;
          for (uint32_t k = 0; k < counts[size_t(y) * w + x]; ++k, ++p.next)
            p.add(index_class(p.next), glm::dvec3(1.0 + sigma * normal(rng)));
          any |= counts[size_t(y) * w + x] > 0;
        }
      if (!any) break;
      errors = adaptive_errors(film, s.pool_radius, s.rule);
    }
    // Mean counts of each half, two pixels clear of the seam.
    double calm = 0, noisy = 0;
    int n = 0;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w / 2 - 2; ++x) calm += film.at(x, y).next, noisy += film.at(w - 1 - x, y).next, ++n;
    return std::pair{calm / n, noisy / n};
  };
  auto [calm, noisy] = simulate(AdaptiveRule::least_squares, 2e-4);
  EXPECT_GT(calm, 16.0 * 1.25) << "the threshold must leave the minimum";
  EXPECT_GT(noisy / calm, 4.0 / 1.25) << calm << " " << noisy;
  EXPECT_LT(noisy / calm, 4.0 * 1.25) << calm << " " << noisy;
  auto [calm_relative, noisy_relative] = simulate(AdaptiveRule::relative, 0.02);
  EXPECT_GT(noisy_relative / calm_relative, 16.0 / 1.25) << calm_relative << " " << noisy_relative;
  EXPECT_LT(noisy_relative / calm_relative, 16.0 * 1.25) << calm_relative << " " << noisy_relative;
}

// The window takes the larger of the pixel's own error and the window's mean: a noisy
// pixel among calm ones keeps its own; a calm one among noisy ones takes theirs.
TEST(AdaptiveErrors, PoolingNeverLowersAPixel) {
  Film film = film_of(3, 3, 8, 0.5, 0.5);
  film.at(1, 1) = film_of(1, 1, 8, 0.2, 0.8).pixels[0];
  std::vector<float> own = adaptive_errors(film, 0), pooled = adaptive_errors(film, 1);
  EXPECT_EQ(pooled[4], own[4]);
  EXPECT_GT(pooled[0], 0.0f);
  EXPECT_NEAR(pooled[0], own[4] / 4, 1e-6);  // the corner's window holds 4 pixels
  EXPECT_EQ(own[0], 0.0f);
}

TEST(NextPassCounts, MinimumFirstThenAQuarterAsAPowerOfTwoUpToTheMaximum) {
  AdaptiveSettings s{0.01, 16, 100, 0};
  Film empty(2, 1);
  std::vector<float> unknown(2, INFINITY);
  EXPECT_EQ(next_pass_counts(empty, unknown, s), (std::vector<uint32_t>{16, 16}));
  Film film = film_of(2, 1, 16, 0.2, 0.4);
  film.pixels[1].next = 96;
  // 16 / 4 = 4; 96 / 4 = 24, cut to the 4 left before 100.
  EXPECT_EQ(next_pass_counts(film, adaptive_errors(film, 0), s), (std::vector<uint32_t>{4, 4}));
  film.pixels[0].next = 52;  // a quarter is 13: 8, so that 52 + 8 = 60 ends a block of 4 and of 8
  EXPECT_EQ(next_pass_counts(film, adaptive_errors(film, 0), s)[0], 8u);
  film.pixels[0].next = 64;  // a quarter is a power of two already
  EXPECT_EQ(next_pass_counts(film, adaptive_errors(film, 0), s)[0], 16u);
  film.pixels[1].next = 100;
  EXPECT_EQ(next_pass_counts(film, adaptive_errors(film, 0), s)[1], 0u);
}

// One unconverged pixel keeps going those of its 3x3 neighbourhood that have fewer samples
// than it, and no others.
TEST(NextPassCounts, DilateTheUnconvergedByOnePixelUpToItsCount) {
  Film film = film_of(5, 5, 16, 0.5, 0.5);
  film.at(3, 2).next = 20;
  film.at(2, 1).next = 20;  // a neighbour as far along as the unconverged pixel
  std::vector<float> errors(25, 0.0f);
  errors[2 * 5 + 3] = 1.0f;  // pixel (3, 2)
  std::vector<uint32_t> counts = next_pass_counts(film, errors, {0.01, 16, 1024, 0});
  for (int y = 0; y < 5; ++y)
    for (int x = 0; x < 5; ++x) {
      const bool neighbour = std::abs(x - 3) <= 1 && std::abs(y - 2) <= 1;
      EXPECT_EQ(counts[size_t(y) * 5 + x] > 0, neighbour && !(x == 2 && y == 1)) << x << "," << y;
    }
}

// Inside an emitting sphere of albedo 0.5, paths of one segment see a constant 1 (a flat
// image: every pixel converges at the minimum), longer ones are noisy.
class AdaptiveRender : public testing::Test {
 protected:
  test::TemporaryDirectory dir{"adaptive"};
  Scene scene;
  std::unique_ptr<RayTracer> tracer;
  std::unique_ptr<Lights> lights;

  void SetUp() override {
    test::TestCamera camera;
    camera.position = {0, 0, 0};
    camera.yfov = 1.2f;
    std::string path = dir.file("furnace.gltf", test::gltf_json({test::inward_sphere(1.0f, 12, 24, 0)},
                                                                 {{glm::vec3(0.5f), glm::vec3(1.0f)}}, &camera));
    std::vector<std::string> warnings;
    scene = load_gltf_scene(path, {}, warnings);
    tracer = std::make_unique<RayTracer>(scene);
    lights = std::make_unique<Lights>(scene);
  }

  Film render(int depth, const AdaptiveSettings& s, const std::string& sequence = "pmj02") {
    Film film(16, 16);
    SceneView view{scene, *tracer, *lights};
    std::vector<float> errors;
    while (adaptive_pass(view, make_sequence(sequence, 4), {depth, 0, LightStrategy::mis}, film, s,
                         {}, errors).samples > 0) {}
    return film;
  }

  // Renders the furnace at depth 4 with random and checks the stopped pixels' true error,
  // `error(pixel, truth)`: below the threshold on average, above 3x it in at most 1%.
  template <class Error>
  void expect_stopped_pixels_within(const AdaptiveSettings& s, Error error) {
    const int depth = 4;
    const double truth = (1 - std::pow(0.5, depth)) / (1 - 0.5);  // the furnace's radiance
    Film film = render(depth, s, "random");
    double sum = 0;
    int stopped = 0, far_above = 0;
    for (const PixelSums& p : film.pixels) {
      if (p.next >= s.max_spp) continue;
      const double e = error(p, truth);
      sum += e;
      ++stopped;
      far_above += e > 3 * s.threshold;
    }
    ASSERT_GT(stopped, 200);
    EXPECT_LT(sum / stopped, s.threshold);
    EXPECT_LE(far_above, stopped / 100);
    std::printf("stopped pixels: %d, mean true error / threshold %.3f, above 3x: %d\n", stopped,
                sum / stopped / s.threshold, far_above);
  }
};

TEST_F(AdaptiveRender, AFlatImageConvergesAtTheMinimum) {
  for (AdaptiveRule rule : {AdaptiveRule::relative, AdaptiveRule::least_squares}) {
    Film film = render(1, {0.01, 8, 1024, 1, rule});
    for (const PixelSums& p : film.pixels) EXPECT_EQ(p.next, 8u) << adaptive_rule_name(rule);
  }
}

// Both rules' settings for the furnace at depth 4 (radiance 1.875): thresholds at which some
// pixels stop before 256 spp and some do not.
const AdaptiveSettings relative_settings{0.02, 16, 256, 1, AdaptiveRule::relative};
const AdaptiveSettings least_squares_settings{0.005, 16, 256, 1, AdaptiveRule::least_squares};

// Every pixel ends converged (error below the threshold) or at the maximum.
TEST_F(AdaptiveRender, EndsWithEveryPixelConvergedOrAtTheMaximum) {
  for (const AdaptiveSettings& s : {relative_settings, least_squares_settings}) {
    Film film = render(4, s);
    std::vector<float> errors = adaptive_errors(film, s.pool_radius, s.rule);
    bool some_stopped_early = false;
    for (size_t i = 0; i < film.pixels.size(); ++i) {
      EXPECT_TRUE(errors[i] < s.threshold || film.pixels[i].next == s.max_spp) << i << adaptive_rule_name(s.rule);
      EXPECT_EQ(film.pixels[i].next % 4, 0u);
      some_stopped_early |= film.pixels[i].next < s.max_spp;
    }
    EXPECT_TRUE(some_stopped_early) << adaptive_rule_name(s.rule);
  }
}

// No damage: with independent classes (random), a stopped pixel's true error, measured as
// the estimate is but against the closed form, is below the threshold on average, and no more
// than 3x it in all but a few pixels (one pixel's estimate is a one-sample draw: a pixel
// whose true error is 3x the threshold still passes the pooled test now and then).
TEST_F(AdaptiveRender, StoppedPixelsAreWithinTheThreshold) {
  const AdaptiveSettings s{0.05, 16, 4096, 1};
  expect_stopped_pixels_within(s, [](const PixelSums& p, double truth) {
    const glm::dvec3 m = p.mean();
    return (std::abs(m.x - truth) + std::abs(m.y - truth) + std::abs(m.z - truth)) / (1e-4 + std::sqrt(3 * truth));
  });
}

// The same for the least-squares rule, whose error is the deviation of the mean over the
// square root of the count: a pixel stops in the pass its estimate first falls below T, one
// that adds at least a quarter, so its estimate is then within (T / 1.25, T), and its
// estimate is unbiased for independent samples (the window's gain is then near 1). The true
// error, |mean - truth| over the channels, is that deviation times a half-normal draw (mean
// 0.8), so it must be below T on average; above 3x it takes a draw beyond about 3 or a
// sample deviation low by a third, together about 0.3% of pixels: at most 1% are allowed.
TEST_F(AdaptiveRender, StoppedPixelsAreWithinTheLeastSquaresThreshold) {
  const AdaptiveSettings s{0.002, 16, 4096, 1, AdaptiveRule::least_squares};
  expect_stopped_pixels_within(s, [](const PixelSums& p, double truth) {
    const glm::dvec3 d = p.mean() - glm::dvec3(truth);
    return std::sqrt(glm::dot(d, d) / p.samples());
  });
}

TEST_F(AdaptiveRender, BitIdenticalAcrossThreadCounts) {
  for (const AdaptiveSettings& s : {relative_settings, least_squares_settings}) {
    Film films[2] = {Film(1, 1), Film(1, 1)};
    for (int threads : {1, 2}) {
      tbb::global_control limit(tbb::global_control::max_allowed_parallelism, size_t(threads));
      films[threads - 1] = render(4, s);
    }
    for (size_t i = 0; i < films[0].pixels.size(); ++i) {
      const PixelSums &a = films[0].pixels[i], &b = films[1].pixels[i];
      ASSERT_EQ(a.next, b.next) << i << adaptive_rule_name(s.rule);
      ASSERT_EQ(a.sum[0], b.sum[0]) << i;
      ASSERT_EQ(a.sum[1], b.sum[1]) << i;
    }
  }
}

}  // namespace
}  // namespace pmj
