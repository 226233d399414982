add_executable(pmjtrace_statistical_tests
  test_adaptive.cpp
  test_convergence.cpp
  test_direct_lighting.cpp
  test_scene_lights.cpp
  test_render.cpp)
target_include_directories(pmjtrace_statistical_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(pmjtrace_statistical_tests PRIVATE pmjtrace_analysis pmjtrace_bench GTest::gtest_main)
target_compile_definitions(pmjtrace_statistical_tests PRIVATE PMJTRACE_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes")
gtest_discover_tests(pmjtrace_statistical_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS statistical)

set(script_tests)
# Each scene against its reference image (tests/references/, from scripts/make_references.py);
# the comparator must also catch a scene broken on purpose.
set(reference_failures ${CMAKE_CURRENT_BINARY_DIR}/reference-failures)
foreach(scene cornell-box teapots-checker teapots-textured teapots-arealight dof motion-blur teapots-glossy teapots-sky)
  add_test(NAME reference.${scene}
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/reference_test.py $<TARGET_FILE:pmjtrace> ${PROJECT_SOURCE_DIR} ${scene}
            --failure-dir ${reference_failures})
  list(APPEND script_tests reference.${scene})
endforeach()
foreach(defect light camera)
  add_test(NAME reference.detects_broken_${defect}
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/reference_test.py $<TARGET_FILE:pmjtrace> ${PROJECT_SOURCE_DIR} cornell-box
            --bad ${defect} --failure-dir ${reference_failures})
  list(APPEND script_tests reference.detects_broken_${defect})
endforeach()
add_test(NAME reference.detects_broken_roughness
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/reference_test.py $<TARGET_FILE:pmjtrace> ${PROJECT_SOURCE_DIR} teapots-glossy
          --bad roughness --failure-dir ${reference_failures})
list(APPEND script_tests reference.detects_broken_roughness)

# The seed's findings on the discontinuous scenes: pixel sampling (under two area lights, with
# bounces), and the area light alone. Screen-space modes: the first samples' error moves to
# high frequencies, on pixel sampling and on the area light alone.
foreach(scene teapots-checker teapots-arealight)
  add_test(NAME findings.${scene}
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/findings_test.py $<TARGET_FILE:pmjtrace> ${PROJECT_SOURCE_DIR} ${scene})
  add_test(NAME screen_space.${scene}
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/screen_space_test.py $<TARGET_FILE:pmjtrace> ${PROJECT_SOURCE_DIR} ${scene})
  list(APPEND script_tests findings.${scene} screen_space.${scene})
endforeach()

# Adaptive sampling: how well the classes estimate the error, and what adaptivity gains.
foreach(claim calibration benefit)
  add_test(NAME adaptive.${claim}
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/adaptive_test.py $<TARGET_FILE:pmjtrace> ${PROJECT_SOURCE_DIR} cornell-box
            ${claim})
  list(APPEND script_tests adaptive.${claim})
endforeach()
set_tests_properties(${script_tests} PROPERTIES LABELS statistical)
