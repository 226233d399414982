# The sequence module: the C++ standard library and, for the vectorised batched draws alone
# (batched_draws.cpp, dispatched at run time to the CPU's instruction set), Google Highway.
# No header includes Highway, so it stays a private dependency.
add_library(samplers STATIC
  batched_draws.cpp
  halton.cpp
  progressive_jittered.cpp
  sequence.cpp
  stochastic_02.cpp)
target_include_directories(samplers PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(samplers PRIVATE hwy::hwy)
