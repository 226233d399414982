# The sequence module: no dependency beyond the C++ standard library.
add_library(samplers STATIC
  halton.cpp
  progressive_jittered.cpp
  sequence.cpp
  stochastic_02.cpp)
target_include_directories(samplers PUBLIC ${PROJECT_SOURCE_DIR})
