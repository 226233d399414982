// `pmjtrace render`: progressive path tracing of a glTF scene into a multi-layer EXR.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <memory>
#include <optional>
#include <unistd.h>

#include <tbb/global_control.h>

#include "cli/commands.h"
#include "cli/options.h"
#include "film/atomic_file.h"
#include "film/exr_file.h"
#include "film/png_preview.h"
#include "render/adaptive.h"
#include "render/gltf_scene.h"
#include "render/image_decoding.h"
#include "render/renderer.h"
#include "sampling/sequence_traits.h"

namespace pmj {

namespace {

struct RenderOptions {
  std::string scene = PMJTRACE_DEFAULT_SCENE;
  uint32_t spp = 64;
  uint32_t pass_spp = 0;  // 0: doubling passes
  std::string sequence = "pmj02";
  uint64_t seed = 1;
  std::string resolution = "512x512";  // without --res: 512 high, the camera's aspect wide
  int max_depth = 5;
  int roulette_depth = 3;
  std::string strategy = "mis";
  int threads = 0;
  std::string output = "render.exr";
  std::string png;
  float exposure = 0.0f;
  double time_limit = 0.0;
  std::string camera;
  std::string debug_sample;
  std::string resume;
  std::string shutter;
  bool fixed_pixel = false;
  std::string pairing;  // empty: the sequence's default_pairing
  std::string screen_space = "independent";
  std::string intersection{intersection_name(default_intersection)};
  double adaptive = 0;  // the threshold; 0: uniform sampling
  uint32_t min_spp = 16;
  uint32_t max_spp = 0;  // 0: --spp
  std::optional<int> adaptive_pool;
  std::string adaptive_rule = "relative";
  std::string png_spp;
  bool even_odd_classes = false;
  std::optional<SampleRange> range;  // --sample-range; the whole of [0, --spp) without it
  LightingOptions lighting;
  PassObserver observer;             // not an option: the caller's, if any
  // Which options the user gave, for checking them against a resumed file.
  bool gave_sequence = false, gave_seed = false, gave_resolution = false, gave_output = false, gave_pairing = false,
       gave_screen_space = false, gave_adaptive_rule = false, gave_intersection = false, gave_max_depth = false,
       gave_roulette_depth = false, gave_strategy = false, gave_camera = false, gave_shutter = false;
};

std::atomic<bool> interrupted{false};
extern "C" void on_interrupt(int) { interrupted = true; }


// A bar redrawn in place on a terminal; one plain line per pass otherwise (logs, pipes).
// `converged` < 0: uniform sampling, where every pixel has `done` samples.
void report_progress(bool terminal, int pass, uint32_t done, uint32_t total, double rate, double eta,
                     double converged) {
  if (converged >= 0) {
    std::fprintf(stderr, "%spass %d: %.1f%% of pixels converged, at most %u/%u spp, %.2f Msamples/s   %s",
                 terminal ? "\r" : "", pass, 100 * converged, done, total, rate * 1e-6, terminal ? "" : "\n");
    return;
  }
  if (!terminal) {
    std::fprintf(stderr, "pass %d: %u/%u spp, %.2f Msamples/s, ETA %.1f s\n", pass, done, total, rate * 1e-6, eta);
    return;
  }
  constexpr int width = 30;
  int filled = int(double(width) * done / total);
  std::string bar(size_t(filled), '#');
  bar.resize(width, '.');
  std::fprintf(stderr, "\r[%s] pass %d, %u/%u spp, %.2f Msamples/s, ETA %.1f s   ", bar.c_str(), pass, done, total,
               rate * 1e-6, eta);
}

std::optional<LightStrategy> parse_strategy(const std::string& s) {
  if (s == "mis") return LightStrategy::mis;
  if (s == "light") return LightStrategy::light_only;
  if (s == "bsdf") return LightStrategy::bsdf_only;
  return std::nullopt;
}

// Shutter times as --shutter takes them, so that they read back as the same floats.
std::string shutter_text(double open, double close) {
  char text[64];
  std::snprintf(text, sizeof text, "%.9g,%.9g", open, close);
  return text;
}

const char* class_split_name(bool even_odd) { return even_odd ? "even-odd" : "sequence"; }

// The film of a resumed render, with the options it was made with taken over (and those the
// user gave checked against them).
RenderFile resume_film(RenderOptions& o) {
  RenderFile file = read_exr_state(o.resume);
  const RenderMetadata& stored = file.metadata;
  // What the options cannot be, the file must not hold either.
  auto known = [&](const char* key, const std::string& value, bool ok) {
    if (!ok)
      throw std::runtime_error(o.resume + ": the attribute '" + key + "' holds '" + value +
                               "', which pmjtrace does not know");
  };
  known("pmjtrace.intersection", stored.intersection, parse_intersection(stored.intersection).has_value());
  known("pmjtrace.strategy", stored.strategy, parse_strategy(stored.strategy).has_value());
  known("pmjtrace.classes", stored.classes,
        stored.classes == class_split_name(false) || stored.classes == class_split_name(true));
  known("pmjtrace.maxDepth", std::to_string(stored.max_depth), stored.max_depth >= 1 && stored.max_depth <= 64);
  known("pmjtrace.rouletteDepth", std::to_string(stored.roulette_depth), stored.roulette_depth <= 64);
  if (stored.adaptive)
    known("pmjtrace.adaptiveRule", stored.adaptive->rule, parse_adaptive_rule(stored.adaptive->rule).has_value());
  auto adopt = [&](std::string& option, bool given, const char* name, std::string_view value) {
    if (given && option != value)
      throw std::runtime_error("--" + std::string(name) + " " + option + " differs from the " + std::string(value) +
                               " stored in " + o.resume);
    option = value;
  };
  adopt(o.sequence, o.gave_sequence, "sequence", stored.sequence);
  std::string seed = std::to_string(o.seed);
  adopt(seed, o.gave_seed, "seed", std::to_string(stored.seed));
  o.seed = stored.seed;
  adopt(o.resolution, o.gave_resolution, "res", std::to_string(file.film.width) + "x" + std::to_string(file.film.height));
  std::string pixel = o.fixed_pixel ? "centre" : "box";
  adopt(pixel, o.fixed_pixel, "fixed-pixel: pixel sampling", pixel_sampling_name(stored.layout.pixel));
  o.fixed_pixel = stored.layout.pixel == PixelSampling::centre;
  if (stored.adaptive) adopt(o.adaptive_rule, o.gave_adaptive_rule, "adaptive-rule", stored.adaptive->rule);
  adopt(o.pairing, o.gave_pairing, "pairing", pairing_name(stored.layout.pairing));
  adopt(o.screen_space, o.gave_screen_space, "screen-space", screen_space_name(stored.layout.screen));
  adopt(o.intersection, o.gave_intersection, "intersection", stored.intersection);
  auto adopt_count = [&](int& option, bool given, const char* name, int value) {
    std::string text = std::to_string(option);
    adopt(text, given, name, std::to_string(value));
    option = value;
  };
  adopt_count(o.max_depth, o.gave_max_depth, "max-depth", stored.max_depth);
  adopt_count(o.roulette_depth, o.gave_roulette_depth, "roulette-depth", stored.roulette_depth);
  adopt(o.strategy, o.gave_strategy, "strategy", stored.strategy);
  adopt(o.camera, o.gave_camera, "camera", stored.camera);
  std::string classes = class_split_name(o.even_odd_classes);
  adopt(classes, o.even_odd_classes, "even-odd-classes: classes", stored.classes);
  o.even_odd_classes = stored.classes == class_split_name(true);
  // The scene's shutter, or the one given then; one given now is checked once the scene loads.
  if (!o.gave_shutter) o.shutter = shutter_text(stored.shutter_open, stored.shutter_close);
  if (!o.gave_output) o.output = o.resume;
  // Adaptive sampling leaves pixels at different counts; a uniform render must not.
  if (o.adaptive == 0) {
    const uint32_t next = file.film.pixels.front().next;
    for (const auto& p : file.film.pixels)
      if (p.next != next)
        throw std::runtime_error(o.resume + ": cannot resume: pixels hold different sample counts (an adaptive "
                                 "render: resume it with --adaptive)");
    if (stored.ranges.empty() || stored.ranges.back().end() != next)
      throw std::runtime_error(o.resume + ": cannot resume: its pmjtrace.sampleRanges '" +
                               format_sample_ranges(stored.ranges) + "' do not end at its next sample, " +
                               std::to_string(next));
  }
  if (o.adaptive == 0 && o.range && (stored.ranges.empty() || stored.ranges.back().start != o.range->start))
    throw std::runtime_error("--sample-range " + format_sample_ranges({*o.range}) + " does not continue " + o.resume +
                             ", which holds " + format_sample_ranges(stored.ranges) +
                             " (give the start of its last range, or --spp for the index to render up to)");
  return file;
}

Scene load_scene(const RenderOptions& o) {
  SceneLoadOptions load_options;
  load_options.camera = o.camera;
  load_options.decode_image = decode_image_with_oiio;
  if (!o.shutter.empty()) {
    float open, close;
    char end;
    if (std::sscanf(o.shutter.c_str(), "%f,%f%c", &open, &close, &end) != 2 || !std::isfinite(open) ||
        !std::isfinite(close) || close < open)
      throw std::runtime_error("--shutter: expected OPEN,CLOSE with OPEN <= CLOSE, got '" + o.shutter + "'");
    load_options.shutter = std::pair{open, close};
  }
  std::vector<std::string> warnings;
  auto print_warnings = [&] {
    for (const auto& w : warnings) std::fprintf(stderr, "pmjtrace: warning: %s\n", w.c_str());
  };
  try {
    Scene scene = load_gltf_scene(o.scene, load_options, warnings);
    light_scene(scene, o.lighting, warnings);
    print_warnings();
    return scene;
  } catch (const SceneError&) {
    print_warnings();  // they may say why the scene could not be used
    throw;
  }
}

SampleLayout sample_layout(const RenderOptions& o) {
  return {o.fixed_pixel ? PixelSampling::centre : PixelSampling::box, *parse_pairing(o.pairing),
          *parse_screen_space(o.screen_space)};
}

void debug_sample(const RenderOptions& o, const SceneView& view, const Sequence& sequence,
                  const PathSettings& settings, int width, int height) {
  int x, y;
  unsigned index;
  if (std::sscanf(o.debug_sample.c_str(), "%d,%d,%u", &x, &y, &index) != 3 || x < 0 || y < 0 || x >= width ||
      y >= height)
    throw std::runtime_error("--debug-sample: expected x,y,i inside the image, got '" + o.debug_sample + "'");
  glm::vec3 l = render_sample(view, sequence, settings, width, height, x, y, index, sample_layout(o));
  std::printf("pixel (%d, %d) sample %u: %.9g %.9g %.9g\n", x, y, index, l.x, l.y, l.z);
}

// What a render starts from: an empty film, or a resumed one with its time and ranges.
struct Start {
  Film film;
  double seconds = 0;
  SampleRanges ranges;  // held before this run
};

// Passes until the sample index `end` (--spp, or the end of --sample-range; adaptively,
// until every pixel converges), writing the EXR (and PNGs) after each pass, or after a later
// one when passes are short, and after the last; the film may hold samples already.
void render_progressively(const RenderOptions& o, const SceneView& view, const Sequence& sequence,
                          const PathSettings& settings, Start& start_state) {
  Film& film = start_state.film;
  const bool adaptive = o.adaptive > 0;
  const AdaptiveRule rule = *parse_adaptive_rule(o.adaptive_rule);
  const AdaptiveSettings adaptive_settings{o.adaptive, o.min_spp, o.max_spp ? o.max_spp : o.spp,
                                           o.adaptive_pool.value_or(default_pool_radius(rule)), rule};
  auto most_samples = [&] {
    uint32_t n = 0;
    for (const auto& p : film.pixels) n = std::max(n, p.next);
    return n;
  };
  // A uniform render's progress counts from the start of its range: [first, end).
  const uint32_t first = most_samples();
  const uint32_t base = o.range ? o.range->start : 0;
  const uint32_t end = adaptive ? adaptive_settings.max_spp : o.range ? uint32_t(o.range->end()) : o.spp;
  if (!adaptive && first >= end) {
    std::fprintf(stderr, "pmjtrace: %s already holds samples %s; nothing to do (raise %s)\n", o.resume.c_str(),
                 format_sample_ranges(start_state.ranges).c_str(), o.range ? "the --sample-range count" : "--spp");
    return;
  }
  const double seconds_before = start_state.seconds;
  auto held_ranges = [&] {
    SampleRanges ranges = start_state.ranges;
    if (const uint32_t now = most_samples(); now > first) ranges.push_back({first, now - first});
    return *disjoint_union(ranges);  // the new range starts where the held ones end
  };
  interrupted = false;  // a process may render more than once (the Python module)
  std::signal(SIGINT, on_interrupt);
  const bool terminal = isatty(fileno(stderr));
  const double pixels = double(film.width) * film.height;
  auto start = std::chrono::steady_clock::now();
  uint64_t non_finite = 0, samples = 0;
  std::vector<float> errors;
  bool unsaved = false;
  double saved_at = 0, save_seconds = 0;
  auto save = [&](double seconds) {
    const auto save_start = std::chrono::steady_clock::now();
    RenderMetadata meta{.sequence = o.sequence,
                        .seed = o.seed,
                        .scene = o.scene,
                        .scene_hash = view.scene.content_hash,
                        .camera = o.camera,
                        .environment = environment_description(view.scene),
                        .layout = sample_layout(o),
                        .spp = double(most_samples()),
                        .render_seconds = seconds_before + seconds,
                        .shutter_open = view.scene.shutter_open,
                        .shutter_close = view.scene.shutter_close,
                        .intersection = o.intersection,
                        .max_depth = o.max_depth,
                        .roulette_depth = o.roulette_depth,
                        .strategy = o.strategy,
                        .classes = class_split_name(o.even_odd_classes),
                        .ranges = {},
                        .adaptive = std::nullopt};
    if (adaptive) {
      meta.adaptive = RenderMetadata::Adaptive{o.adaptive, o.adaptive_rule, double(film.samples()) / pixels};
    } else {
      meta.ranges = held_ranges();
      meta.spp = double(samples_in(meta.ranges));
    }
    write_exr(o.output, film, meta, errors);
    if (!o.png.empty()) write_png_preview(o.png, film, o.exposure);
    if (!o.png_spp.empty()) write_spp_heat_map(o.png_spp, film);
    save_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - save_start).count();
    saved_at = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    unsaved = false;
  };
  for (int pass = 0; !interrupted; ++pass) {
    PassStats stats;
    double converged = -1;
    if (adaptive) {
      stats = adaptive_pass(view, sequence, settings, film, adaptive_settings, sample_layout(o), errors);
      if (stats.samples == 0) break;
      converged = double(std::count_if(errors.begin(), errors.end(), [&](float e) { return e < o.adaptive; })) /
                  double(errors.size());
    } else {
      const uint32_t done = most_samples();
      if (done >= end) break;
      uint32_t count = o.pass_spp ? o.pass_spp : std::max<uint32_t>(1, done - base);
      stats = render_pass(view, sequence, settings, film, std::min(count, end - done), sample_layout(o),
                          o.even_odd_classes ? ClassSplit::even_odd : ClassSplit::sequence);
    }
    samples += stats.samples;
    non_finite += stats.non_finite;
    for (const auto& b : stats.first_non_finite)
      std::fprintf(stderr, "pmjtrace: warning: non-finite or out-of-range radiance at pixel (%d, %d) sample %u "
                   "(replay with --debug-sample %d,%d,%u)\n", b.x, b.y, b.index, b.x, b.y, b.index);
    double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const uint32_t done = most_samples() - (adaptive ? 0 : base);
    unsaved = true;
    // Short passes (adaptive ones) would spend most of their time compressing the EXR: save
    // once the time since the last save is ten times what that save took, and always at the end.
    if (seconds - saved_at >= 10 * save_seconds) save(seconds);
    double rate = double(samples) / seconds;
    const uint32_t total = end - (adaptive ? 0 : base);
    const double eta = (total - done) * pixels / rate;
    report_progress(terminal, pass + 1, done, total, rate, eta, converged);
    if (o.observer && !o.observer({pass + 1, done, total, rate, eta, converged})) break;
    if (o.time_limit > 0 && seconds >= o.time_limit) break;
  }
  if (unsaved) save(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  if (terminal) std::fprintf(stderr, "\n");
  if (non_finite)
    std::fprintf(stderr, "pmjtrace: warning: %llu non-finite or out-of-range (2^31 and beyond) samples were not accumulated\n",
                 (unsigned long long)non_finite);
  if (interrupted) {
    if (adaptive)
      std::fprintf(stderr, "pmjtrace: interrupted; %s holds at most %u spp\n", o.output.c_str(), most_samples());
    else
      std::fprintf(stderr, "pmjtrace: interrupted; %s holds samples %s\n", o.output.c_str(),
                   format_sample_ranges(held_ranges()).c_str());
    throw ExitStatus{130};
  }
}

void run_render(RenderOptions o) {
  std::optional<RenderFile> resumed;
  if (!o.resume.empty()) resumed.emplace(resume_film(o));
  // The options that can be checked before the scene loads are.
  auto [width, height] = parse_resolution(o.resolution);
  for (const std::string& output : {o.output, o.png, o.png_spp})
    if (!output.empty()) check_output_path(output);
  Scene scene = load_scene(o);
  if (resumed) {
    const RenderMetadata& stored = resumed->metadata;
    if (stored.scene_hash != scene.content_hash)
      throw std::runtime_error(o.scene + ": its files differ from those " + o.resume +
                               " was rendered from (pmjtrace.sceneHash " + stored.scene_hash + ", now " +
                               scene.content_hash + ")");
    if (const std::string environment = environment_description(scene); environment != stored.environment)
      throw std::runtime_error("the scene is lit by the environment '" + environment + "', " + o.resume +
                               " by '" + stored.environment + "' (pmjtrace.environment): give the same --env options");
    if (scene.shutter_open != stored.shutter_open || scene.shutter_close != stored.shutter_close)
      throw std::runtime_error("--shutter " + o.shutter + " differs from the " +
                               shutter_text(stored.shutter_open, stored.shutter_close) + " stored in " + o.resume);
  }
  if (!o.gave_resolution && !resumed && scene.camera.aspect > 0) {
    height = 512;
    width = std::clamp(int(std::lround(512 * scene.camera.aspect)), 1, 16384);
  }
  check_memory_for(width, height);
  Sequence sequence = make_sequence(o.sequence, o.seed);
  if (o.pairing.empty()) o.pairing = pairing_name(default_pairing(sequence));
  const SampleLayout layout = sample_layout(o);
  if (!supports_pairing(sequence, layout.pairing))
    throw std::runtime_error("--pairing " + o.pairing + ": " + o.sequence + " cannot be paired so (naive: " +
                             sequences_supporting(Pairing::naive) +
                             "; stratified: " + sequences_supporting(Pairing::stratified) + ")");
  if (!supports_screen_space(sequence, layout.screen))
    throw std::runtime_error("--screen-space " + o.screen_space + ": " + o.sequence +
                             " loses its strata under a digit xor (use " + sequences_supporting(layout.screen) + ")");
  PathSettings settings{o.max_depth, o.roulette_depth, *parse_strategy(o.strategy)};
  std::unique_ptr<tbb::global_control> limit;
  if (o.threads > 0)
    limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, o.threads);
  RayTracer tracer(scene, *parse_intersection(o.intersection));
  Lights lights(scene);
  SceneView view{scene, tracer, lights};
  if (!o.debug_sample.empty()) return debug_sample(o, view, sequence, settings, width, height);
  Start start = resumed ? Start{std::move(resumed->film), resumed->metadata.render_seconds, resumed->metadata.ranges}
                        : Start{Film(width, height), 0, {}};
  if (!resumed && o.range)
    for (PixelSums& p : start.film.pixels) p.next = o.range->start;
  render_progressively(o, view, sequence, settings, start);
}

}  // namespace

void add_render_command(CLI::App& app, PassObserver observer) {
  auto o = std::make_shared<RenderOptions>();
  o->observer = std::move(observer);
  auto* cmd = app.add_subcommand("render", "Render a glTF scene progressively into a multi-layer EXR");
  cmd->add_option("scene", o->scene, "glTF scene (.gltf or .glb); default: the shipped Cornell box")
      ->capture_default_str();
  cmd->add_option("--spp", o->spp, "Samples per pixel")->check(CLI::Range(1u, 1u << 24))->capture_default_str();
  cmd->add_option("--pass-spp", o->pass_spp, "Samples per pass (default: doubling passes 1, 1, 2, 4, ...)")
      ->check(CLI::Range(1u, 1u << 24));
  cmd->add_option("--sequence", o->sequence, "Sample sequence")->check(sequence_validator())->capture_default_str();
  cmd->add_option("--seed", o->seed, "Sequence seed")->check(seed_validator())->capture_default_str();
  cmd->add_option("--res", o->resolution, "Image size WIDTHxHEIGHT")->capture_default_str();
  cmd->add_option("--max-depth", o->max_depth, "Maximum path segments (1: emitters seen directly)")
      ->check(CLI::Range(1, 64))->capture_default_str();
  cmd->add_option("--roulette-depth", o->roulette_depth, "Russian roulette after this many segments (0: off)")
      ->check(CLI::Range(0, 64))->capture_default_str();
  cmd->add_option("--strategy", o->strategy, "Light transport: mis, light (next-event only) or bsdf")
      ->check(CLI::IsMember({"mis", "light", "bsdf"}))->capture_default_str();
  cmd->add_option("--threads", o->threads, "Worker threads (0: all cores)")->check(CLI::Range(0, 1024));
  cmd->add_option("-o,--output", o->output, "Output EXR")->capture_default_str();
  cmd->add_option("--png", o->png, "Also write an sRGB PNG preview");
  cmd->add_option("--exposure", o->exposure, "Exposure of the PNG preview, in stops")->check(finite_range(-30.0, 30.0));
  cmd->add_option("--time-limit", o->time_limit, "Stop after the pass that passes this many seconds")
      ->check(finite_range(0.0, 1e9));
  cmd->add_option("--camera", o->camera, "Camera node or camera name (default: the first)");
  cmd->add_option("--shutter", o->shutter,
                  "Shutter interval OPEN,CLOSE in animation seconds (default: the camera node's "
                  "extras.shutter, or none)");
  cmd->add_option("--debug-sample", o->debug_sample, "Print the radiance of one sample: x,y,i");
  cmd->add_flag("--fixed-pixel", o->fixed_pixel,
                "Sample every pixel at its centre: only the lens, time, light and BSDF dimensions vary");
  cmd->add_option("--pairing", o->pairing,
                  "How the pixel's pattern combines with the lens, time, first light point and first BSDF "
                  "direction: naive (each in the sequence's order: correlated), shuffled (each order "
                  "shuffled), stratified (orders chosen so that every power-of-two prefix, and every aligned "
                  "block, is stratified in 4D, 3D or 5D). Default: stratified for sobol-xor, sobol-owen "
                  "and pmj02, shuffled for the others")
      ->check(CLI::IsMember(names_of(all_pairings, pairing_name)));
  cmd->add_option("--screen-space", o->screen_space,
                  "How pixels' first samples relate across the screen: independent, blocks (stratified over "
                  "each 4x4 block of pixels) or blue-noise (placed by a blue-noise mask, for blue-noise error)")
      ->check(CLI::IsMember(names_of(all_screen_spaces, screen_space_name)))
      ->capture_default_str();
  add_intersection_option(*cmd, o->intersection);
  add_lighting_options(*cmd, o->lighting);
  cmd->add_option("--adaptive", o->adaptive,
                  "Adaptive sampling: pixels stop once their error estimate (the two sample classes' difference "
                  "over the square root of brightness, as Cycles' noise threshold below 1) falls below this")
      ->check(finite_range(1e-9, 1e9));
  cmd->add_option("--max-spp", o->max_spp, "Adaptive: most samples a pixel gets (default: --spp)")
      ->check(CLI::Range(4u, 1u << 24));
  add_adaptive_options(*cmd, o->min_spp, o->adaptive_pool, o->adaptive_rule);
  cmd->add_option("--png-spp", o->png_spp, "Also write a heat map of the sample counts as PNG");
  cmd->add_flag("--even-odd-classes", o->even_odd_classes,
                "Split the A and B layers by index parity instead of the sequence's class rule (to compare the "
                "two as error estimates; not with --adaptive)");
  auto* range = cmd->add_option_function<std::string>(
      "--sample-range",
      [o](const std::string& text) {
        const auto ranges = parse_sample_ranges(text);
        if (!ranges || ranges->size() != 1)
          throw CLI::ValidationError("--sample-range", "expected START:COUNT (COUNT >= 1, START + COUNT <= 2^32), got '" +
                                                           text + "'");
        o->range = ranges->front();
      },
      "Render only sample indices [START, START+COUNT) of every pixel, as START:COUNT, for "
      "`pmjtrace merge` to add to renders of other ranges (uniform sampling; instead of --spp)");
  cmd->add_option("--resume", o->resume,
                  "Continue the render stored in this EXR (its sequence, seed and size; written back "
                  "to it unless -o is given)");
  cmd->callback([o, cmd, range] {
    RenderOptions options = *o;
    options.gave_sequence = cmd->count("--sequence") > 0;
    options.gave_seed = cmd->count("--seed") > 0;
    options.gave_resolution = cmd->count("--res") > 0;
    options.gave_output = cmd->count("--output") > 0;
    options.gave_pairing = cmd->count("--pairing") > 0;
    options.gave_screen_space = cmd->count("--screen-space") > 0;
    options.gave_adaptive_rule = cmd->count("--adaptive-rule") > 0;
    options.gave_intersection = cmd->count("--intersection") > 0;
    options.gave_max_depth = cmd->count("--max-depth") > 0;
    options.gave_roulette_depth = cmd->count("--roulette-depth") > 0;
    options.gave_strategy = cmd->count("--strategy") > 0;
    options.gave_camera = cmd->count("--camera") > 0;
    options.gave_shutter = cmd->count("--shutter") > 0;
    if (range->count() && cmd->count("--spp"))
      throw std::runtime_error("--sample-range gives the samples to render: it cannot be combined with --spp");
    if (range->count() && options.adaptive > 0)
      throw std::runtime_error("--sample-range cannot be combined with --adaptive: an adaptive render's pixels "
                               "hold different counts, which no fixed range describes");
    const bool adaptive_options = cmd->count("--min-spp") || cmd->count("--max-spp") || cmd->count("--adaptive-pool") ||
                                  cmd->count("--adaptive-rule");
    if (options.even_odd_classes && options.adaptive > 0)
      throw std::runtime_error("--even-odd-classes cannot be combined with --adaptive");
    if (adaptive_options && options.adaptive == 0)
      throw std::runtime_error("--min-spp, --max-spp, --adaptive-pool and --adaptive-rule need --adaptive");
    if (options.adaptive > 0 && options.min_spp > (options.max_spp ? options.max_spp : options.spp))
      throw std::runtime_error("--min-spp " + std::to_string(options.min_spp) + " exceeds the most samples a pixel gets");
    run_render(std::move(options));
  });
}

}  // namespace pmj
