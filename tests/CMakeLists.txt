# Three kinds of test, each a folder and a CTest label of the same name:
#   unit         properties of one piece, exact or nearly so: `ctest -L unit` (seconds)
#   statistical  estimates against closed forms and reference images, with tolerances from
#                their variance
#   end_to_end   the command line and the scripts, run on the built binary
#   cluster      scripts/farm.py on a real Dask scheduler and workers on this machine
#   python       the Python module under pytest
# Shared test helpers are in support/, included as "support/NAME.h".
include(GoogleTest)
add_subdirectory(unit)
add_subdirectory(statistical)
add_subdirectory(end_to_end)
add_subdirectory(cluster)
add_subdirectory(python)
# Sanitizers and fuzzing (labels sanitize and fuzz): the normal tree's tests build and run an
# instrumented tree each (build/sanitize, build/fuzz); those trees add neither test again.
if(NOT PMJTRACE_SANITIZE AND NOT PMJTRACE_FUZZ)
  add_subdirectory(sanitize)
endif()
add_subdirectory(fuzz)
