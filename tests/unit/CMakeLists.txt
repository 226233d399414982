add_executable(pmjtrace_unit_tests
  test_allocation_bound.cpp
  test_batched_draws.cpp
  test_bsdf.cpp
  test_bits.cpp
  test_blue_noise.cpp
  test_classes.cpp
  test_exact_sum.cpp
  test_hit_filters.cpp
  test_hit_lanes.cpp
  test_image_comparison.cpp
  test_light_lanes.cpp
  test_metadata.cpp
  test_pairing.cpp
  test_ray_batches.cpp
  test_reference_files.cpp
  test_sample_ranges.cpp
  test_scatter_kernel.cpp
  test_scene_loading.cpp
  test_screen_space.cpp
  test_self_intersection.cpp
  test_sequences.cpp
  test_spherical_triangle.cpp
  test_stratification.cpp
  test_textures.cpp
  test_warps.cpp)
target_include_directories(pmjtrace_unit_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(pmjtrace_unit_tests PRIVATE pmjtrace_analysis GTest::gtest_main)
target_compile_definitions(pmjtrace_unit_tests PRIVATE PMJTRACE_REFERENCES_DIR="${PROJECT_SOURCE_DIR}/tests/references")
gtest_discover_tests(pmjtrace_unit_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)

# What calls OpenImageIO, apart: loading it costs every test process ~0.18 s at start.
add_executable(pmjtrace_image_tests test_error_distribution.cpp)
target_link_libraries(pmjtrace_image_tests PRIVATE pmjtrace_analysis GTest::gtest_main)
gtest_discover_tests(pmjtrace_image_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
