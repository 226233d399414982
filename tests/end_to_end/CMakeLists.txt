set(data ${PROJECT_SOURCE_DIR}/tests/data)

# The plotting scripts run on the built binary, plot_points.py on the Python module in build/python
# (they need Debian's numpy and matplotlib).
add_test(NAME scripts.plot_convergence
  COMMAND ${PROJECT_SOURCE_DIR}/scripts/plot_convergence.py --function fulldisk
          --sequences random,pmj02 --count 256 --trials 16 --pmjtrace $<TARGET_FILE:pmjtrace>
          -o ${CMAKE_CURRENT_BINARY_DIR}/convergence_fulldisk.png)
add_test(NAME scripts.plot_points
  COMMAND ${PROJECT_SOURCE_DIR}/scripts/plot_points.py --sequence pmj02 --spectrum-seeds 4 -o ${CMAKE_CURRENT_BINARY_DIR}/points_pmj02.png)
add_test(NAME scripts.plot_spectra
  COMMAND ${PROJECT_SOURCE_DIR}/scripts/plot_points.py --compare pmj02,pmj02bn,pjbn --spectrum-seeds 4 -o ${CMAKE_CURRENT_BINARY_DIR}/spectra.png)
add_test(NAME scripts.plot_compare
  COMMAND ${PROJECT_SOURCE_DIR}/scripts/plot_compare.py ${data}/compare-sample.csv -o ${CMAKE_CURRENT_BINARY_DIR})

add_test(NAME cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:pmjtrace>)
add_test(NAME render_cli
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/render_cli_test.sh $<TARGET_FILE:pmjtrace>
          ${PROJECT_SOURCE_DIR}/scenes/cornell-box.gltf ${data}/textured-screen.gltf)
add_test(NAME merge_cli
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/merge_cli_test.sh $<TARGET_FILE:pmjtrace> ${PROJECT_SOURCE_DIR}/scenes/cornell-box.gltf)

# Hostile scene files and command lines (scripts/make_hostile_scenes.py): each refused with a
# message naming the file and the element, or rendered with finite pixels, never a crash, a hang
# or an unbounded allocation. And small valid glTF files covering what the Khronos sample
# models use (scripts/make_gltf_corpus.py): each renders without a warning, and the unsupported
# extensions are refused when required and warned about when optional.
add_test(NAME hostile_scenes
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/hostile_scenes_test.py $<TARGET_FILE:pmjtrace> ${PROJECT_SOURCE_DIR})
add_test(NAME gltf_corpus
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/gltf_corpus_test.py $<TARGET_FILE:pmjtrace> ${PROJECT_SOURCE_DIR})

set_tests_properties(scripts.plot_convergence scripts.plot_points scripts.plot_spectra scripts.plot_compare cli
                     render_cli merge_cli hostile_scenes gltf_corpus PROPERTIES LABELS end_to_end)
