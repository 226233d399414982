# The scene loader's fuzz target (libFuzzer), built in its own clang tree by scripts/fuzz.sh:
# CXX=clang++ cmake -DPMJTRACE_FUZZ=ON. The libraries it links are compiled with
# -fsanitize=fuzzer-no-link,address,undefined (the top CMakeLists.txt); it alone links
# libFuzzer's main.
if(PMJTRACE_FUZZ)
  add_executable(fuzz_scene_loader fuzz_scene_loader.cpp)
  target_link_libraries(fuzz_scene_loader PRIVATE pmjtrace_render)
  target_link_options(fuzz_scene_loader PRIVATE -fsanitize=fuzzer)
elseif(NOT PMJTRACE_SANITIZE)
  # One minute of fuzzing from the normal tree, after building the fuzz tree (the timeout
  # covers that build), in one process per core (it takes them all: PROCESSORS). It fails
  # when the run wrote a crash, leak, timeout or out-of-memory input; those are kept in
  # fuzz/crashes/ under this tree.
  cmake_host_system_information(RESULT cores QUERY NUMBER_OF_LOGICAL_CORES)
  add_test(NAME fuzz.scene_loader COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/fuzz.sh 60)
  set_tests_properties(fuzz.scene_loader PROPERTIES
    LABELS fuzz TIMEOUT 3600 PROCESSORS ${cores}
    ENVIRONMENT "PMJTRACE_FUZZ_TREE=${PROJECT_BINARY_DIR}/fuzz;PMJTRACE_FUZZ_JOBS=${cores}")
endif()
