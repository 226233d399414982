# The whole project again, built with AddressSanitizer and UndefinedBehaviorSanitizer
# (PMJTRACE_SANITIZE, see the top CMakeLists.txt) in sanitize/ under this build tree, and its
# tests run there: the GoogleTest unit and statistical tests and the end_to_end tests of the
# command line. The python statistical tests (reference, findings, screen_space, adaptive) are
# left out: they take ~7 minutes uninstrumented, the instrumented renderer is ~10x slower, and
# they run the renderer code that the end_to_end renders and the statistical GoogleTests
# already run under the sanitizers. On 2 cores (an AMD EPYC Zen 5) the build takes ~6
# minutes and the run ~6.
#
# The tree is built with this tree's compiler, so that both trees compile the same code.
#
# sanitize.configure and sanitize.build set up the fixture sanitize.tests needs, so
# `ctest -L sanitize` builds the tree first and a failed build skips the run. The sanitized
# tree has none of these tests (nor the fuzz test): it never builds another tree.
set(sanitized_tree ${PROJECT_BINARY_DIR}/sanitize)
cmake_host_system_information(RESULT cores QUERY NUMBER_OF_LOGICAL_CORES)

add_test(NAME sanitize.configure
  COMMAND ${CMAKE_COMMAND} -S ${PROJECT_SOURCE_DIR} -B ${sanitized_tree} -G Ninja
          -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER} -DPMJTRACE_SANITIZE=ON)
set_tests_properties(sanitize.configure PROPERTIES
  LABELS sanitize FIXTURES_SETUP sanitize_configured TIMEOUT 300)

# The build takes every core (PROCESSORS), so that ctest -j runs nothing beside it.
add_test(NAME sanitize.build COMMAND ${CMAKE_COMMAND} --build ${sanitized_tree} --parallel ${cores})
set_tests_properties(sanitize.build PROPERTIES
  LABELS sanitize FIXTURES_REQUIRED sanitize_configured FIXTURES_SETUP sanitized_tree TIMEOUT 3600
  PROCESSORS ${cores})

# One run of all three labels, so that ctest -j packs the long tests (render_cli, the furnace)
# beside the short ones. run_sanitized.sh sets ASAN_OPTIONS and UBSAN_OPTIONS and fails when a
# test fails or any sanitizer report was written, to a file or to a test's output.
add_test(NAME sanitize.tests
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_sanitized.sh ${CMAKE_CTEST_COMMAND} ${sanitized_tree}
          -j ${cores} -L "^(unit|statistical|end_to_end)$" -E "^(reference|findings|screen_space|adaptive)\\.")
set_tests_properties(sanitize.tests PROPERTIES
  LABELS sanitize FIXTURES_REQUIRED sanitized_tree TIMEOUT 3600 PROCESSORS ${cores})
