# The Python module under pytest, against the pmjtrace binary built beside it.
if(PMJTRACE_PYTHON)
  foreach(suite sequences render bad_input)
    add_test(NAME python.${suite}
      COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/test_${suite}.py)
    set_tests_properties(python.${suite} PROPERTIES LABELS python
      ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;PMJTRACE_BINARY=$<TARGET_FILE:pmjtrace>")
  endforeach()
endif()

# The notebook-style example in docs/ runs and writes its figures.
if(PMJTRACE_PYTHON)
  add_test(NAME python.tour
    COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/docs/examples/sequences_tour.py ${CMAKE_CURRENT_BINARY_DIR}/tour)
  set_tests_properties(python.tour PROPERTIES LABELS python ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python"
    PASS_REGULAR_EXPRESSION "wrote .*tour_points.png.*tour_spectra.png.*tour_convergence.png")
endif()
