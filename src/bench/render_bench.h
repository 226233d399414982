// `pmjtrace bench-render`: the renderer's speed against raw Embree rays on one scene, and
// where a path's time goes, printed as a report.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace pmj {

struct RenderBenchOptions {
  std::string scene;
  int width = 1024, height = 1024;
  uint32_t spp = 1;  // per renderer pass
  int threads = 0;   // 0: all cores
  double seconds = 0.5;  // minimum per timing
  std::vector<std::string> sequences;  // the renderer is timed with each
};

void run_render_bench(const RenderBenchOptions& options);

}  // namespace pmj
