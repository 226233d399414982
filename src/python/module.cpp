// The compiled half of the Python module `pmjtrace` (python/pmjtrace/__init__.py is the
// other): the sequences as NumPy arrays, the commands run in process with their own
// argument checks, and render files read and written with their exact state.
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <algorithm>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "cli/commands.h"
#include "cli/options.h"
#include "film/exr_file.h"
#include "samplers/sequence.h"

namespace py = pybind11;

namespace pmj {
namespace {

// The CLI's own limit on a point set, so that no call allocates without bound.
constexpr uint64_t max_points = uint64_t(1) << 26;

// A Python integer in [0, max] as an unsigned value; ValueError naming the argument
// otherwise (pybind11's own conversion gives a TypeError for a negative number).
uint64_t unsigned_argument(const py::handle& value, const char* name, uint64_t max) {
  if (!py::isinstance<py::int_>(value) || py::isinstance<py::bool_>(value))
    throw py::value_error(std::string(name) + ": expected an integer, got " + std::string(py::str(py::type::of(value))));
  const py::int_ number = py::reinterpret_borrow<py::int_>(value);
  if (number < py::int_(0) || number > py::int_(max))
    throw py::value_error(std::string(name) + ": " + std::string(py::repr(number)) + " is outside [0, " +
                          std::to_string(max) + "]");
  return number.cast<uint64_t>();
}

Sequence sequence_argument(const std::string& name, const py::handle& seed) {
  const uint64_t s = unsigned_argument(seed, "seed", std::numeric_limits<uint64_t>::max());
  try {
    return make_sequence(name, s);
  } catch (const std::invalid_argument& e) {
    throw py::value_error(e.what());
  }
}

// Samples [start, start + count) of one pattern, or their classes.
template <class Value, class Fill>
py::array_t<Value> over_pattern(const std::string& name, const py::handle& count, const py::handle& seed,
                                const py::handle& domain, const py::handle& dimension, const py::handle& start,
                                std::vector<py::ssize_t> shape_after, Fill fill) {
  const uint64_t n = unsigned_argument(count, "count", max_points);
  const uint64_t first = unsigned_argument(start, "start", std::numeric_limits<uint32_t>::max());
  if (first + n > uint64_t(std::numeric_limits<uint32_t>::max()) + 1)
    throw py::value_error("start + count: past the last index, 2^32 - 1");
  const uint64_t d = unsigned_argument(domain, "domain", std::numeric_limits<uint64_t>::max());
  const uint32_t pair = uint32_t(unsigned_argument(dimension, "dimension", std::numeric_limits<uint32_t>::max()));
  const Sequence sequence = sequence_argument(name, seed);
  std::vector<py::ssize_t> shape{py::ssize_t(n)};
  shape.insert(shape.end(), shape_after.begin(), shape_after.end());
  py::array_t<Value> out(shape);
  Value* data = out.mutable_data();
  {
    py::gil_scoped_release released;
    std::visit([&](const auto& s) { fill(s.pattern(d, pair), uint32_t(first), uint32_t(n), data); }, sequence);
  }
  return out;
}

py::array_t<float> points(const std::string& name, const py::handle& count, const py::handle& seed,
                          const py::handle& domain, const py::handle& dimension, const py::handle& start) {
  return over_pattern<float>(name, count, seed, domain, dimension, start, {2},
                             [](const auto& pattern, uint32_t first, uint32_t n, float* out) {
                               for (uint32_t i = 0; i < n; ++i) {
                                 const Point2 p = pattern.sample(first + i);
                                 out[2 * size_t(i)] = p.x, out[2 * size_t(i) + 1] = p.y;
                               }
                             });
}

py::array_t<int8_t> classes(const std::string& name, const py::handle& count, const py::handle& seed,
                            const py::handle& domain, const py::handle& dimension, const py::handle& start) {
  return over_pattern<int8_t>(name, count, seed, domain, dimension, start, {},
                              [](const auto& pattern, uint32_t first, uint32_t n, int8_t* out) {
                                for (uint32_t i = 0; i < n; ++i) out[i] = int8_t(pattern.sample_class(first + i));
                              });
}

// The samples at any integer array of indices, of shape indices.shape + (2,): the batched,
// vectorised draw (batched_draws.h), without the GIL.
py::array_t<float> sample(const std::string& name, const py::handle& seed, const py::handle& domain,
                          const py::handle& dimension, const py::handle& indices_argument) {
  const uint64_t d = unsigned_argument(domain, "domain", std::numeric_limits<uint64_t>::max());
  const uint32_t pair = uint32_t(unsigned_argument(dimension, "dimension", std::numeric_limits<uint32_t>::max()));
  const Sequence sequence = sequence_argument(name, seed);
  const py::array given = py::array::ensure(indices_argument);
  if (!given) throw py::value_error("indices: expected an array of integers");
  if (const char kind = given.dtype().kind(); kind != 'i' && kind != 'u')
    throw py::value_error("indices: expected integers, got an array of " + std::string(py::str(given.dtype())));
  const size_t n = size_t(given.size());
  std::vector<uint32_t> narrow;
  std::span<const uint32_t> indices;
  if (given.dtype().is(py::dtype::of<uint32_t>()) && (given.flags() & py::array::c_style)) {
    indices = {static_cast<const uint32_t*>(given.data()), n};  // as they are
  } else {
    // As 64-bit signed (uint64 beyond 2^63 reads as negative and is refused).
    const auto wide = py::array_t<int64_t, py::array::c_style | py::array::forcecast>::ensure(given);
    const int64_t* index = wide.data();
    narrow.resize(n);
    bool outside = false;
    for (size_t k = 0; k < n; ++k) {
      outside |= index[k] < 0 || index[k] > int64_t(std::numeric_limits<uint32_t>::max());
      narrow[k] = uint32_t(index[k]);
    }
    if (outside) {
      const size_t k = size_t(std::find_if(index, index + n, [](int64_t i) {
                         return i < 0 || i > int64_t(std::numeric_limits<uint32_t>::max());
                       }) - index);
      throw py::value_error("indices: " + std::to_string(index[k]) + " (at flat position " + std::to_string(k) +
                            ") is outside [0, 2^32 - 1]");
    }
    indices = narrow;
  }
  std::vector<py::ssize_t> shape(given.shape(), given.shape() + given.ndim());
  shape.push_back(2);
  py::array_t<float> out(shape);
  static_assert(sizeof(Point2) == 2 * sizeof(float));
  auto* points = reinterpret_cast<Point2*>(out.mutable_data());
  {
    py::gil_scoped_release released;
    std::visit([&](const auto& s) { s.pattern(d, pair).sample(indices, std::span(points, n)); }, sequence);
  }
  return out;
}

// Runs `pmjtrace ARGS...` in this process. A bad argument or file raises ValueError with
// the command line's message; Ctrl-C ends a render after its pass, as in the CLI, and then
// raises KeyboardInterrupt; `progress(report)` is called after each pass of a render, and
// an exception it raises ends the render (after writing the pass) and is raised again.
void run(std::vector<std::string> args, const py::object& progress) {
  std::optional<py::error_already_set> raised;
  PassObserver observer;
  if (!progress.is_none())
    observer = [&](const PassReport& r) {
      py::gil_scoped_acquire held;
      try {
        py::dict report;
        report["pass"] = r.pass, report["done"] = r.done, report["total"] = r.total;
        report["samples_per_second"] = r.samples_per_second, report["eta_seconds"] = r.eta_seconds;
        report["converged"] = r.converged < 0 ? py::object(py::none()) : py::object(py::float_(r.converged));
        const py::object answer = progress(report);
        return answer.is_none() || answer.cast<bool>();
      } catch (py::error_already_set& e) {
        raised.emplace(std::move(e));
        return false;
      }
    };
  CLI::App app{"pmjtrace"};
  add_all_commands(app, observer);
  // CLI11 takes the arguments last first.
  std::reverse(args.begin(), args.end());
  struct sigaction python_handler {};
  sigaction(SIGINT, nullptr, &python_handler);  // the render installs its own
  int status = 0;
  std::string error;
  {
    py::gil_scoped_release released;
    try {
      app.parse(args);
    } catch (const CLI::CallForHelp&) {
      error = app.help();
    } catch (const CLI::CallForAllHelp&) {
      error = app.help("", CLI::AppFormatMode::All);
    } catch (const CLI::ParseError& e) {
      error = e.what();
    } catch (const ExitStatus& e) {
      status = e.status;
    } catch (const std::exception& e) {
      error = e.what();
    }
  }
  sigaction(SIGINT, &python_handler, nullptr);
  if (raised) throw std::move(*raised);
  if (status == 130) {
    PyErr_SetNone(PyExc_KeyboardInterrupt);
    throw py::error_already_set();
  }
  if (!error.empty()) throw py::value_error(error);
  if (status != 0) throw std::runtime_error("pmjtrace exited with status " + std::to_string(status));
}

py::dict metadata_dict(const RenderMetadata& m) {
  py::dict d;
  d["sequence"] = m.sequence, d["seed"] = m.seed, d["scene"] = m.scene, d["scene_hash"] = m.scene_hash;
  d["camera"] = m.camera, d["environment"] = m.environment;
  d["pixel_sampling"] = std::string(pixel_sampling_name(m.layout.pixel));
  d["pairing"] = std::string(pairing_name(m.layout.pairing));
  d["screen_space"] = std::string(screen_space_name(m.layout.screen));
  d["spp"] = m.spp, d["render_seconds"] = m.render_seconds;
  d["shutter"] = py::make_tuple(m.shutter_open, m.shutter_close), d["intersection"] = m.intersection;
  d["max_depth"] = m.max_depth, d["roulette_depth"] = m.roulette_depth, d["strategy"] = m.strategy;
  d["classes"] = m.classes;
  py::list ranges;
  for (const SampleRange& r : m.ranges) ranges.append(py::make_tuple(r.start, r.count));
  d["sample_ranges"] = ranges;
  if (m.adaptive) {
    d["adaptive_threshold"] = m.adaptive->threshold, d["adaptive_rule"] = m.adaptive->rule;
    d["mean_spp"] = m.adaptive->mean_spp;
  }
  return d;
}

// One of a render's images, (height, width, 3) float32, from its exact state.
template <class Value>
py::array_t<float> colour_image(const Film& film, Value value) {
  py::array_t<float> out({py::ssize_t(film.height), py::ssize_t(film.width), py::ssize_t(3)});
  float* data = out.mutable_data();
  for (size_t i = 0; i < film.pixels.size(); ++i) {
    const glm::dvec3 v = value(film.pixels[i]);
    for (int c = 0; c < 3; ++c) data[3 * i + size_t(c)] = float(v[c]);
  }
  return out;
}

RenderFile read_render(const std::filesystem::path& path) {
  try {
    return read_exr_state(path.string());
  } catch (const std::exception& e) {
    throw py::value_error(e.what());
  }
}

}  // namespace
}  // namespace pmj

PYBIND11_MODULE(_pmjtrace, m) {
  using namespace pmj;
  m.doc() = "pmjtrace's compiled core; use the package pmjtrace";
  m.def("sequences", [] {
    py::list out;
    for (const SequenceInfo& info : sequence_catalogue())
      out.append(py::make_tuple(std::string(info.name), std::string(info.summary)));
    return out;
  });
  m.def("points", &points, py::arg("name"), py::arg("count"), py::arg("seed") = 1, py::arg("domain") = 0,
        py::arg("dimension") = 0, py::arg("start") = 0);
  m.def("classes", &classes, py::arg("name"), py::arg("count"), py::arg("seed") = 1, py::arg("domain") = 0,
        py::arg("dimension") = 0, py::arg("start") = 0);
  m.def("sample", &sample, py::arg("name"), py::arg("seed"), py::arg("domain"), py::arg("dimension"),
        py::arg("indices"));
  m.def("run", &run, py::arg("args"), py::arg("progress") = py::none());

  py::class_<RenderFile>(m, "Render")
      .def_property_readonly("rgb", [](const RenderFile& f) { return colour_image(f.film, [](const PixelSums& p) { return p.mean(); }); })
      .def_property_readonly("a", [](const RenderFile& f) { return colour_image(f.film, [](const PixelSums& p) { return p.class_mean(0); }); })
      .def_property_readonly("b", [](const RenderFile& f) { return colour_image(f.film, [](const PixelSums& p) { return p.class_mean(1); }); })
      .def_property_readonly("spp",
                             [](const RenderFile& f) {
                               py::array_t<uint32_t> out({py::ssize_t(f.film.height), py::ssize_t(f.film.width)});
                               uint32_t* data = out.mutable_data();
                               for (size_t i = 0; i < f.film.pixels.size(); ++i) data[i] = f.film.pixels[i].samples();
                               return out;
                             })
      .def_property_readonly("error",
                             [](const RenderFile& f) -> py::object {
                               if (f.error.empty()) return py::none();
                               py::array_t<float> out({py::ssize_t(f.film.height), py::ssize_t(f.film.width)});
                               std::copy(f.error.begin(), f.error.end(), out.mutable_data());
                               return out;
                             })
      .def_property_readonly("metadata", [](const RenderFile& f) { return metadata_dict(f.metadata); })
      .def("write",
           [](const RenderFile& f, const std::filesystem::path& path) {
             try {
               write_exr(path.string(), f.film, f.metadata, f.error);
             } catch (const std::exception& e) {
               throw py::value_error(e.what());
             }
           },
           py::arg("path"));
  m.def("read_exr", &read_render, py::arg("path"));
}
