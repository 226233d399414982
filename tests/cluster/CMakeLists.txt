# scripts/farm.py on a real Dask scheduler and two workers on 127.0.0.1 (Debian's
# python3-distributed): split renders, a compare sweep, a killed worker, failing tasks.
add_test(NAME cluster.farm COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/farm_test.py $<TARGET_FILE:pmjtrace> ${PROJECT_SOURCE_DIR})
set_tests_properties(cluster.farm PROPERTIES LABELS cluster TIMEOUT 900 PROCESSORS 2)
