add_executable(pmjtrace_tests
  test_adaptive.cpp
  test_allocation_bound.cpp
  test_bits.cpp
  test_blue_noise.cpp
  test_classes.cpp
  test_convergence.cpp
  test_direct_lighting.cpp
  test_image_comparison.cpp
  test_metadata.cpp
  test_pairing.cpp
  test_render.cpp
  test_scene_loading.cpp
  test_screen_space.cpp
  test_self_intersection.cpp
  test_sequences.cpp
  test_spherical_triangle.cpp
  test_stratification.cpp
  test_textures.cpp)
target_link_libraries(pmjtrace_tests PRIVATE pmjtrace_analysis pmjtrace_bench GTest::gtest_main)
include(GoogleTest)
gtest_discover_tests(pmjtrace_tests DISCOVERY_TIMEOUT 60)

# What needs OpenImageIO, apart: linking it costs every test process ~0.18 s at start.
add_executable(pmjtrace_image_tests test_error_distribution.cpp)
target_link_libraries(pmjtrace_image_tests PRIVATE pmjtrace_analysis GTest::gtest_main)
gtest_discover_tests(pmjtrace_image_tests DISCOVERY_TIMEOUT 60)

# The plotting scripts run on the built binary (they need Debian's numpy and matplotlib).
add_test(NAME scripts.plot_convergence
  COMMAND ${PROJECT_SOURCE_DIR}/scripts/plot_convergence.py --function fulldisk
          --sequences random,pmj02 --count 256 --trials 16 --pmjtrace $<TARGET_FILE:pmjtrace>
          -o ${CMAKE_CURRENT_BINARY_DIR}/convergence_fulldisk.png)
add_test(NAME scripts.plot_points
  COMMAND ${PROJECT_SOURCE_DIR}/scripts/plot_points.py --sequence pmj02 --spectrum-seeds 4
          --pmjtrace $<TARGET_FILE:pmjtrace> -o ${CMAKE_CURRENT_BINARY_DIR}/points_pmj02.png)
add_test(NAME scripts.plot_spectra
  COMMAND ${PROJECT_SOURCE_DIR}/scripts/plot_points.py --compare pmj02,pmj02bn,pjbn --spectrum-seeds 4
          --pmjtrace $<TARGET_FILE:pmjtrace> -o ${CMAKE_CURRENT_BINARY_DIR}/spectra.png)
add_test(NAME scripts.plot_compare
  COMMAND ${PROJECT_SOURCE_DIR}/scripts/plot_compare.py ${CMAKE_CURRENT_SOURCE_DIR}/data/compare-sample.csv
          -o ${CMAKE_CURRENT_BINARY_DIR})

add_test(NAME cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:pmjtrace>)
add_test(NAME render_cli
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/render_cli_test.sh $<TARGET_FILE:pmjtrace>
          ${PROJECT_SOURCE_DIR}/scenes/cornell-box.gltf ${CMAKE_CURRENT_SOURCE_DIR}/data/textured-screen.gltf)

# Each scene against its reference image (tests/references/, from scripts/make_references.py);
# the comparator must also catch a scene broken on purpose.
set(reference_failures ${CMAKE_CURRENT_BINARY_DIR}/reference-failures)
foreach(scene cornell-box teapots-checker teapots-textured teapots-arealight dof motion-blur)
  add_test(NAME reference.${scene}
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/reference_test.py $<TARGET_FILE:pmjtrace> ${PROJECT_SOURCE_DIR} ${scene}
            --failure-dir ${reference_failures})
endforeach()
foreach(defect light camera)
  add_test(NAME reference.detects_broken_${defect}
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/reference_test.py $<TARGET_FILE:pmjtrace> ${PROJECT_SOURCE_DIR} cornell-box
            --bad ${defect} --failure-dir ${reference_failures})
endforeach()

# The seed's findings on the discontinuous scenes: pixel sampling (under two area lights, with
# bounces), and the area light alone.
foreach(scene teapots-checker teapots-arealight)
  add_test(NAME findings.${scene}
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/findings_test.py $<TARGET_FILE:pmjtrace> ${PROJECT_SOURCE_DIR} ${scene})
endforeach()

# Screen-space modes: the first samples' error moves to high frequencies, on pixel sampling
# and on the area light alone.
foreach(scene teapots-checker teapots-arealight)
  add_test(NAME screen_space.${scene}
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/screen_space_test.py $<TARGET_FILE:pmjtrace> ${PROJECT_SOURCE_DIR} ${scene})
endforeach()

# Adaptive sampling: how well the classes estimate the error, and what adaptivity gains.
add_test(NAME adaptive.calibration
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/adaptive_test.py $<TARGET_FILE:pmjtrace> ${PROJECT_SOURCE_DIR} cornell-box
          calibration)
add_test(NAME adaptive.benefit
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/adaptive_test.py $<TARGET_FILE:pmjtrace> ${PROJECT_SOURCE_DIR} cornell-box benefit)
