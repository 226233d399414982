# One library per folder, each depending only on those before it:
#   samplers <- sampling <- film <- render <- analysis <- cli, and bench <- cli.
# Every include names its folder ("render/renderer.h"), from this folder or the top one.
set(PMJTRACE_INCLUDE_ROOTS ${PROJECT_SOURCE_DIR}/src)

# Turning a sequence into the renderer's samples: the dimension layout, pairing, screen space.
add_library(pmjtrace_sampling STATIC
  sampling/pairing.cpp
  sampling/screen_space.cpp
  sampling/sequence_traits.cpp)
target_include_directories(pmjtrace_sampling PUBLIC ${PMJTRACE_INCLUDE_ROOTS})
target_link_libraries(pmjtrace_sampling PUBLIC samplers)

# The film and its files. OpenImageIO is linked for the PNG preview alone; processes that do
# not call it do not load it (--as-needed), which saves ~0.18 s at every start.
add_library(pmjtrace_film STATIC
  film/atomic_file.cpp
  film/exr_file.cpp
  film/merge.cpp
  film/metadata.cpp
  film/sample_ranges.cpp
  film/pixel_estimates.cpp
  film/png_preview.cpp)
target_link_libraries(pmjtrace_film PUBLIC pmjtrace_sampling OpenEXR::OpenEXR glm::glm OpenImageIO::OpenImageIO)

# The renderer: scene loading, lights, the integrator, passes, adaptive sampling.
add_library(pmjtrace_render STATIC
  render/adaptive.cpp
  render/distribution.cpp
  render/environment.cpp
  render/environment_file.cpp
  render/environment_light.cpp
  render/gltf_file.cpp
  render/gltf_scene.cpp
  render/hit_lanes.cpp
  render/image_decoding.cpp
  render/light_lanes.cpp
  render/lights.cpp
  render/ray_tracer.cpp
  render/renderer.cpp
  render/scatter.cpp
  render/scene_lighting.cpp
  render/texture.cpp)
target_link_libraries(pmjtrace_render PUBLIC pmjtrace_film embree TinyGLTF::TinyGLTF TBB::tbb PRIVATE hwy::hwy)

# The experiments shared by the command line and the tests.
add_library(pmjtrace_analysis STATIC
  analysis/allocation_bound.cpp
  analysis/compare.cpp
  analysis/convergence.cpp
  analysis/error_distribution.cpp
  analysis/image_comparison.cpp
  analysis/integrands.cpp)
target_link_libraries(pmjtrace_analysis PUBLIC pmjtrace_render)

# The benchmarks behind `bench` and `bench-render`.
add_library(pmjtrace_bench STATIC
  bench/render_bench.cpp
  bench/sequence_bench.cpp)
target_link_libraries(pmjtrace_bench PUBLIC pmjtrace_render)

# One file per command.
add_library(pmjtrace_cli STATIC
  cli/bench.cpp
  cli/bench_render.cpp
  cli/commands.cpp
  cli/compare.cpp
  cli/integrate.cpp
  cli/merge.cpp
  cli/options.cpp
  cli/points.cpp
  cli/reference.cpp
  cli/render.cpp)
target_compile_definitions(pmjtrace_cli PRIVATE
  PMJTRACE_DEFAULT_SCENE="${PROJECT_SOURCE_DIR}/scenes/cornell-box.gltf")
target_link_libraries(pmjtrace_cli PUBLIC pmjtrace_analysis pmjtrace_bench CLI11::CLI11)

add_executable(pmjtrace main.cpp)
target_link_libraries(pmjtrace PRIVATE pmjtrace_cli)

# The Python module: build/python/pmjtrace/ holds the package (__init__.py and the compiled
# _pmjtrace), which scripts/setup.sh puts on the user's Python path; `pip install .`
# installs the same two files (pyproject.toml).
if(PMJTRACE_PYTHON)
  pybind11_add_module(_pmjtrace NO_EXTRAS python/module.cpp)  # no LTO: the libraries it links have none
  target_link_libraries(_pmjtrace PRIVATE pmjtrace_cli)
  set(package_dir ${CMAKE_BINARY_DIR}/python/pmjtrace)
  set_target_properties(_pmjtrace PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${package_dir})
  configure_file(python/pmjtrace/__init__.py ${package_dir}/__init__.py COPYONLY)
  install(TARGETS _pmjtrace LIBRARY DESTINATION pmjtrace)
  install(FILES python/pmjtrace/__init__.py DESTINATION pmjtrace)
endif()
