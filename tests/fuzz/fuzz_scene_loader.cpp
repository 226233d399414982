// libFuzzer target for the scene loader, and for what a loaded scene is handed to: the
// Embree scene, the lights and one tiny render pass. Built and run by scripts/fuzz.sh.
//
// Each input is written alone into a fresh folder, as scene.glb when it starts with the GLB
// magic "glTF", else as scene.gltf, so any relative URI it holds resolves inside that folder
// (where there is nothing else) and nowhere outside it. Images go through the renderer's
// OpenImageIO decoder, so their headers are fuzzed too.
//
// A refusal (any std::exception, SceneError or other) is a correct answer. A crash, a
// sanitizer report, a leak, a hang (-timeout) or an allocation over -malloc_limit_mb is a
// finding. To replay one: LSAN_OPTIONS=suppressions=tests/sanitize/lsan.supp
// build/fuzz/fuzz_scene_loader -malloc_limit_mb=1024 FILE (the suppressions are for leaks
// inside OpenImageIO, as in scripts/fuzz.sh).
#include <unistd.h>
#include <xmmintrin.h>

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include <tbb/global_control.h>

#include "film/film.h"
#include "render/gltf_scene.h"
#include "render/image_decoding.h"
#include "render/lights.h"
#include "render/ray_tracer.h"
#include "render/renderer.h"
#include "samplers/sequence.h"

namespace {

namespace fs = std::filesystem;

// This process's own folder (under TMPDIR); each input gets a fresh subfolder in it.
fs::path process_folder;
// One thread: the same input takes the same path every time, which libFuzzer's coverage
// feedback and the replay of a finding rely on.
std::unique_ptr<tbb::global_control> one_thread;

void remove_process_folder() {
  std::error_code ec;
  fs::remove_all(process_folder, ec);
}

void fuzz_one(const uint8_t* data, size_t size) {
  std::error_code ec;
  const fs::path folder = process_folder / "input";
  fs::remove_all(folder, ec);
  fs::create_directory(folder);
  const bool binary = size >= 4 && std::memcmp(data, "glTF", 4) == 0;
  const fs::path path = folder / (binary ? "scene.glb" : "scene.gltf");
  {
    std::ofstream out(path, std::ios::binary);
    out.write(reinterpret_cast<const char*>(data), std::streamsize(size));
    if (!out) std::abort();  // the fuzzer's own folder, not the input: stop loudly
  }

  pmj::SceneLoadOptions options;
  options.decode_image = pmj::decode_image_with_oiio;
  std::vector<std::string> warnings;
  try {
    const pmj::Scene scene = pmj::load_gltf_scene(path.string(), options, warnings);
    const pmj::RayTracer tracer(scene);
    const pmj::Lights lights(scene);
    const pmj::SceneView view{scene, tracer, lights};
    pmj::Film film(4, 4);
    pmj::render_pass(view, pmj::make_sequence("pmj02", 1), pmj::PathSettings{}, film, 1);
  } catch (const std::exception&) {
    // A refusal, with its message: fine.
  }
  fs::remove_all(folder, ec);
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  std::string pattern = (fs::temp_directory_path() / "pmjtrace-fuzz-XXXXXX").string();
  if (!mkdtemp(pattern.data())) {
    std::perror("mkdtemp");
    std::abort();
  }
  process_folder = pattern;
  std::atexit(remove_process_folder);
  one_thread = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, 1);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  // render_pass sets flush-to-zero in the threads it renders in, here this one: restore the
  // caller's modes so that every input is loaded under the same float modes as the first.
  const unsigned float_modes = _mm_getcsr();
  fuzz_one(data, size);
  _mm_setcsr(float_modes);
  return 0;
}
