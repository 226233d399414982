# Experiments shared by the command line and the tests.
add_library(pmjtrace_analysis STATIC
  allocation_bound.cpp
  bench_lane_wavefront.cpp
  convergence.cpp
  image_comparison.cpp
  integrands.cpp)
target_include_directories(pmjtrace_analysis PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pmjtrace_analysis PUBLIC samplers pmjtrace_render TBB::tbb)

# The renderer. OpenImageIO stays out of it: linking it costs ~0.18 s at every start.
add_library(pmjtrace_render STATIC
  render/adaptive.cpp
  render/exr_output.cpp
  render/gltf_scene.cpp
  render/lights.cpp
  render/pixel_estimates.cpp
  render/ray_tracer.cpp
  render/renderer.cpp
  render/texture.cpp)
target_include_directories(pmjtrace_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/render)
target_link_libraries(pmjtrace_render PUBLIC samplers embree TinyGLTF::TinyGLTF OpenEXR::OpenEXR glm::glm TBB::tbb)

# What needs OpenImageIO: texture decoding, the PNG preview and the error's distribution.
add_library(pmjtrace_images STATIC error_distribution.cpp render/image_decoding.cpp render/png_preview.cpp)
target_link_libraries(pmjtrace_images PUBLIC pmjtrace_render OpenImageIO::OpenImageIO)

add_executable(pmjtrace
  main.cpp
  command_bench.cpp
  command_bench_render.cpp
  command_compare.cpp
  command_integrate.cpp
  command_points.cpp
  command_reference.cpp
  command_render.cpp)
target_compile_definitions(pmjtrace PRIVATE
  PMJTRACE_DEFAULT_SCENE="${PROJECT_SOURCE_DIR}/scenes/cornell-box.gltf")
target_link_libraries(pmjtrace PRIVATE pmjtrace_analysis pmjtrace_images CLI11::CLI11)
