// `pmjtrace merge`: renders of disjoint sample ranges of one image, added into one render
// (film/merge.h) that `render --resume` continues.
#include <cstdio>
#include <memory>

#include "cli/commands.h"
#include "film/atomic_file.h"
#include "film/merge.h"

namespace pmj {

namespace {

struct MergeOptions {
  std::vector<std::string> inputs;
  std::string output;
  uint32_t spp = 0;  // 0: gaps allowed
};

void merge(const MergeOptions& o) {
  check_output_path(o.output);
  std::vector<NamedRender> inputs;
  for (const std::string& path : o.inputs) inputs.push_back({path, read_exr_state(path)});
  const RenderFile merged = merge_renders(inputs);
  const SampleRanges& held = merged.metadata.ranges;
  const std::string ranges = format_sample_ranges(held);
  if (o.spp && (held.size() != 1 || held.front().start != 0 || held.front().count != o.spp))
    throw std::runtime_error("--spp " + std::to_string(o.spp) + ": the inputs hold samples " + ranges + ", not 0:" +
                             std::to_string(o.spp));
  if (held.size() > 1 || held.front().start != 0)
    std::fprintf(stderr, "pmjtrace: warning: %s holds samples %s, not a prefix 0:N of each pixel's sequence\n",
                 o.output.c_str(), ranges.c_str());
  write_exr(o.output, merged.film, merged.metadata);
  std::printf("%s: samples %s of %zu renders (%.0f spp, %.1f s of rendering)\n", o.output.c_str(), ranges.c_str(),
              inputs.size(), merged.metadata.spp, merged.metadata.render_seconds);
}

}  // namespace

void add_merge_command(CLI::App& app) {
  auto o = std::make_shared<MergeOptions>();
  auto* cmd = app.add_subcommand("merge", "Add renders of disjoint sample ranges (render --sample-range) of one image "
                                          "into one, bit for bit the render of their union");
  cmd->add_option("inputs", o->inputs, "EXRs written by pmjtrace render")->required()->check(CLI::ExistingFile);
  cmd->add_option("-o,--output", o->output, "Merged EXR")->required();
  cmd->add_option("--spp", o->spp,
                  "Refuse unless the inputs hold exactly samples [0, SPP) (without it, gaps between ranges are "
                  "allowed, with a warning)")
      ->check(CLI::Range(1u, 1u << 24));
  cmd->callback([o] { merge(*o); });
}

}  // namespace pmj
