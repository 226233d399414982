cmake_minimum_required(VERSION 3.25)
project(pmjtrace LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
add_compile_options(-Wall -Wextra)
# The rules over sample dimensions and modes are switches without a default: a case they
# miss is an error, not a warning (sampling/dimensions.h).
add_compile_options(-Werror=switch)
# The vectorised kernels (Highway) compute every lane as the scalar formulas do, for the
# same bits on every instruction set: no product and sum fused into one rounding.
add_compile_options(-ffp-contract=off)
# A shared library nothing calls into is not loaded (OpenImageIO costs ~0.18 s at start).
add_link_options(-Wl,--as-needed)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
# The libraries also go into the Python module, a shared object: position-independent code,
# without the interposable calls between its own functions that -fPIC would otherwise keep.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
add_compile_options(-fno-semantic-interposition)

# Instrumented builds, each configured in a tree of its own by the tests that use it:
#   PMJTRACE_SANITIZE  AddressSanitizer and UndefinedBehaviorSanitizer over everything
#                      (build/sanitize, from tests/sanitize/: CTest label sanitize)
#   PMJTRACE_FUZZ      the same with libFuzzer's coverage, clang only, for the scene loader's
#                      fuzz target (build/fuzz, from scripts/fuzz.sh: CTest label fuzz)
# Any undefined behaviour stops the program (no recovery), like a memory error. -O1 keeps the
# stacks readable and the tests fast enough; it comes after the build type's -O. -g1 (line
# tables: the reports' file, line and function) after its -g: full debug information made
# the instrumented builds a fifth slower to compile, for variables no report prints.
option(PMJTRACE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(PMJTRACE_FUZZ "Build the scene loader's libFuzzer target (clang; with ASan and UBSan)" OFF)
# The Python module (src/python/), not in the instrumented trees: a sanitized module would
# need the sanitizer's runtime preloaded into the interpreter.
option(PMJTRACE_PYTHON "Build the Python module" ON)
if(PMJTRACE_SANITIZE AND PMJTRACE_FUZZ)
  message(FATAL_ERROR "PMJTRACE_SANITIZE and PMJTRACE_FUZZ are separate trees: set one")
endif()
if(PMJTRACE_SANITIZE OR PMJTRACE_FUZZ)
  set(PMJTRACE_PYTHON OFF)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer
                      -O1 -g1)
  add_link_options(-fsanitize=address,undefined)
endif()
if(PMJTRACE_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "PMJTRACE_FUZZ needs clang (CXX=clang++): libFuzzer is part of clang")
  endif()
  # Coverage feedback in every library; the fuzz target alone links libFuzzer (tests/fuzz/).
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

find_package(CLI11 2 CONFIG REQUIRED)
find_package(TBB REQUIRED)
find_package(embree 3 REQUIRED)
find_package(OpenEXR 3 REQUIRED)
find_package(TinyGLTF REQUIRED)
find_package(glm REQUIRED)
find_package(hwy REQUIRED)
find_package(OpenImageIO 2.4 REQUIRED)  # its config needs openimageio-tools installed
# The target lists /usr/include/opencv4, which usually does not exist and fails generation.
get_target_property(oiio_includes OpenImageIO::OpenImageIO INTERFACE_INCLUDE_DIRECTORIES)
list(FILTER oiio_includes EXCLUDE REGEX "opencv")
set_target_properties(OpenImageIO::OpenImageIO PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${oiio_includes}")

if(PMJTRACE_PYTHON)
  # Debian's interpreter, which the scripts use too, unless the caller (scikit-build-core in
  # a virtual environment) names another.
  if(NOT DEFINED Python3_EXECUTABLE AND NOT SKBUILD AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python3 COMPONENTS Interpreter Development.Module REQUIRED)
  find_package(pybind11 2.10 CONFIG REQUIRED)
endif()

add_subdirectory(samplers)
add_subdirectory(src)

include(CTest)
if(BUILD_TESTING)
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
