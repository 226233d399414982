// Statistical tests: convergence rates, relative error levels, independence of dimension
// pairs, and unbiasedness of the full estimate and of each class. All seeded; tolerances
// come from the measured spread, with the significance level stated at each test.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "analysis/convergence.h"
#include "support/sequence_sampling.h"

namespace pmj {
namespace {

using test::samples;

constexpr uint32_t slope_trials = 128;
constexpr uint32_t slope_count = 2048;
// Fit over 16..1024: one power of two short of the largest n (see ConvergenceTable::slope).
constexpr uint32_t fit_lo = 16, fit_hi = 1024;

struct SlopeCase {
  const char* sequence;
  const char* function;
  double steepest, shallowest;  // the range measured for independent generators
};

// Ranges measured on Pixar's pmj02 data and two independent pmj02 generators (the issue's
// anchors), applied to the two Owen-scrambled (0,2)-sequences; random's everywhere; pmj's on
// smooth functions. fulldiskramp here is a cone, whose kink gives variance N^-5/2 under
// Owen scrambling: the slope -5/4 is theory, not a measured range.
constexpr SlopeCase slope_cases[] = {
    {"pmj02", "quarterdisk", -0.79, -0.72},      {"pmj02", "fulldisk", -0.78, -0.73},
    {"pmj02", "triangle", -0.76, -0.70},         {"pmj02", "quartergaussian", -1.50, -1.42},
    {"pmj02", "bilinear", -1.45, -1.41},         {"pmj02", "stepx", -1.39, -1.14},
    {"pmj02", "fulldiskramp", -1.25, -1.25},     {"sobol-owen", "quarterdisk", -0.79, -0.72},
    {"sobol-owen", "fulldisk", -0.78, -0.73},    {"sobol-owen", "triangle", -0.76, -0.70},
    {"sobol-owen", "quartergaussian", -1.50, -1.42}, {"sobol-owen", "bilinear", -1.45, -1.41},
    {"random", "quarterdisk", -0.53, -0.45},     {"random", "fulldisk", -0.53, -0.45},
    {"random", "quartergaussian", -0.53, -0.45}, {"random", "bilinear", -0.53, -0.45},
    {"pmj", "quartergaussian", -1.10, -1.00},    {"pmj", "bilinear", -1.10, -1.00},
};

class Slope : public testing::TestWithParam<SlopeCase> {};

// The slope must fall in the measured range widened by three bootstrap standard
// deviations of our own slope (about 0.3% two-sided if our sequence is as good).
TEST_P(Slope, MatchesIndependentGenerators) {
  const SlopeCase& c = GetParam();
  auto table = measure_convergence(make_sequence(c.sequence, 17), find_integrand(c.function),
                                   slope_count, slope_trials, 4);
  double slope = table.slope(fit_lo, fit_hi);
  double sd = table.slope_bootstrap_sd(fit_lo, fit_hi, 200, 3);
  EXPECT_GE(slope, c.steepest - 3 * sd) << "bootstrap sd " << sd;
  EXPECT_LE(slope, c.shallowest + 3 * sd) << "bootstrap sd " << sd;
}

INSTANTIATE_TEST_SUITE_P(Anchors, Slope, testing::ValuesIn(slope_cases), [](const auto& info) {
  std::string name = std::string(info.param.sequence) + "_" + info.param.function;
  std::replace(name.begin(), name.end(), '-', '_');
  return name;
});

// Trials drawn as different dimension pairs of one domain converge like trials drawn as
// different domains: the decorrelation does not depend on which key varies.
TEST(Slope, Pmj02AcrossDimensionPairs) {
  Sequence pmj02 = make_sequence("pmj02", 17);
  std::vector<std::vector<Point2>> sets;
  for (uint32_t t = 0; t < slope_trials; ++t) sets.push_back(samples(pmj02, 0, t, slope_count));
  auto table = measure_convergence(sets, find_integrand("fulldisk"), 4);
  double slope = table.slope(fit_lo, fit_hi), sd = table.slope_bootstrap_sd(fit_lo, fit_hi, 200, 3);
  EXPECT_GE(slope, -0.78 - 3 * sd);
  EXPECT_LE(slope, -0.73 + 3 * sd);
}

// Mean and standard error of the per-trial errors at row r.
struct MeanError {
  double mean, relative_se;
};
MeanError mean_error_at(const ConvergenceTable& table, size_t r) {
  double s = 0, s2 = 0;
  for (const auto& trial : table.errors) s += trial[r], s2 += trial[r] * trial[r];
  double t = double(table.errors.size()), mean = s / t;
  double sd = std::sqrt(std::max(0.0, s2 / t - mean * mean));
  return {mean, sd / mean / std::sqrt(t)};
}

// pmj02's mean error at 1024 samples is within 1.3x of sobol-owen's on every function
// (either way), allowing three standard errors of the ratio.
TEST(ErrorLevel, Pmj02WithinAFactorOfSobolOwen) {
  constexpr uint32_t trials = 256, n = 1024;
  for (const auto& f : integrands()) {
    auto a = measure_convergence(make_sequence("pmj02", 23), f, n, trials, n);
    auto b = measure_convergence(make_sequence("sobol-owen", 23), f, n, trials, n);
    MeanError ea = mean_error_at(a, 0), eb = mean_error_at(b, 0);
    double ratio = ea.mean / eb.mean;
    double se = ratio * std::hypot(ea.relative_se, eb.relative_se);
    EXPECT_LT(ratio, 1.3 + 3 * se) << f.name;
    EXPECT_GT(ratio, 1 / 1.3 - 3 * se) << f.name;
  }
}

// Two dimension pairs of one pixel, combined coordinate by coordinate, must act as
// independent. Each coordinate is stratified on its own, so when the pairing is random the
// points form a Latin hypercube at every dyadic level, whose variance is that of the
// integrand's interaction part alone: for the quarter disk, whose main effect is
// f1(x) = sqrt(2/pi - x^2) - 1/2 with Var f1 = (2/3)(2/pi)^(3/2) - 1/4, the error is
// sqrt(1 - 2 Var f1 / (1/4)) = 0.539 of random points'. Owen-scrambled, index-shuffled
// pairs must reach that; every sequence must at least not be worse than random (the Latin
// hypercube guarantee, n/(n-1)). Pairs read in the same construction order were not: pmj
// measured 1.13 of random before its pairs were shuffled. Rotated Halton is the exception
// it is known to be: pairs far apart use large prime bases whose radical inverses run in
// long, nearly linear stretches (pairs 0/32 measured 1.3x random), so only its first pairs
// are held to the bound. Halton pairs in different bases do better still (0.2-0.3).
// Tolerances: four standard errors of the ratio, over 256 trials.
TEST(DimensionPairs, AreIndependentForEverySequence) {
  constexpr uint32_t trials = 256, n = 1024;
  Integrand f = find_integrand("quarterdisk");
  auto random = measure_convergence(make_sequence("random", 29), f, n, trials, n);
  MeanError er = mean_error_at(random, 0);
  const double r3 = std::pow(2 / std::numbers::pi, 1.5);
  const double latin_hypercube = std::sqrt(1 - 2 * (2.0 / 3 * r3 - 0.25) / 0.25);
  const std::pair<uint32_t, uint32_t> pairs[] = {{0, 1}, {0, 32}, {5, 37}, {2, 3}};
  for (const auto& name : test::all_sequence_names()) {
    Sequence seq = make_sequence(name, 29);
    const bool owen_scrambled = name == "sobol-owen" || name == "pmj02" || name == "pj" || name == "pmj" ||
                                name == "halton-owen";
    for (auto [da, db] : pairs)
      for (bool use_y : {false, true}) {
        if (name == "halton-rot" && db >= 32) continue;
        std::vector<std::vector<Point2>> sets;
        for (uint32_t t = 0; t < trials; ++t) {
          auto a = samples(seq, t, da, n), b = samples(seq, t, db, n);
          std::vector<Point2> combined(n);
          for (uint32_t i = 0; i < n; ++i)
            combined[i] = use_y ? Point2{a[i].y, b[i].y} : Point2{a[i].x, b[i].x};
          sets.push_back(std::move(combined));
        }
        MeanError e = mean_error_at(measure_convergence(sets, f, n), 0);
        double ratio = e.mean / er.mean, se = ratio * std::hypot(e.relative_se, er.relative_se);
        std::string what = name + ": dimensions " + std::to_string(da) + " and " + std::to_string(db) +
                           (use_y ? " (y)" : " (x)");
        if (name == "random")
          EXPECT_NEAR(ratio, 1.0, 4 * se) << what;
        else
          EXPECT_LT(ratio, (owen_scrambled ? latin_hypercube : 1.0) + 4 * se) << what;
      }
  }
}

// Every estimate is unbiased: the full one at a power of two and between, and each class
// alone. A t-test over 1024 trials per case; a Šidák correction over all cases keeps the
// family's false-alarm rate at 1%.
TEST(Unbiased, FullAndPerClassEstimatesForEverySequence) {
  constexpr uint32_t trials = 1024;
  const char* functions[] = {"quarterdisk", "bilinear", "stepx", "quartergaussian"};
  struct Estimate {
    uint32_t n;
    int only_class;  // -1: all samples
  };
  constexpr Estimate estimates[] = {{64, -1}, {48, -1}, {64, 0}, {64, 1}, {100, 0}};
  auto names = test::all_sequence_names();
  const double cases = double(names.size() * std::size(functions) * std::size(estimates));
  const double alpha = 1 - std::pow(1 - 0.01, 1 / cases);
  // Two-sided normal quantile for alpha (the t distribution with 1023 degrees of freedom
  // is within 0.2% of it), by bisection on erfc.
  double lo = 0, hi = 10;
  for (int i = 0; i < 60; ++i) ((std::erfc((lo + hi) / 2 / std::sqrt(2.0)) > alpha) ? lo : hi) = (lo + hi) / 2;
  const double critical = lo;

  for (const auto& name : names) {
    Sequence seq = make_sequence(name, 31);
    for (const char* fname : functions) {
      Integrand f = find_integrand(fname);
      for (const auto& e : estimates) {
        double s = 0, s2 = 0;
        for (uint32_t t = 0; t < trials; ++t) {
          auto points = samples(seq, t, 3, e.n);
          auto labels = test::classes(seq, t, 3, e.n);
          double sum = 0;
          int count = 0;
          for (uint32_t i = 0; i < e.n; ++i)
            if (e.only_class < 0 || labels[i] == e.only_class) sum += f.f(points[i].x, points[i].y), ++count;
          double estimate = sum / count - f.reference;
          s += estimate, s2 += estimate * estimate;
        }
        double mean = s / trials, sd = std::sqrt(std::max(1e-300, s2 / trials - mean * mean));
        double tstat = mean / (sd / std::sqrt(double(trials)));
        EXPECT_LT(std::abs(tstat), critical)
            << name << ", " << fname << ", n = " << e.n << ", class " << e.only_class
            << ": bias " << mean << ", t = " << tstat;
      }
    }
  }
}

}  // namespace
}  // namespace pmj
