# Unit and integration tests (cmocka under CTest). None needs a GPU: the
# GL tests run on llvmpipe through EGL surfaceless and OSMesa.
function(npr_test name)
  add_executable(${name} ${name}.c)
  target_link_libraries(${name} PRIVATE npr PkgConfig::CMOCKA)
  target_compile_options(${name} PRIVATE ${NPR_WARNINGS})
  target_compile_definitions(${name} PRIVATE
    NPR_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
    NPR_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/tmp")
  add_test(NAME ${name} COMMAND ${name})
  # The tests keep their mesh cache in the build tree, not in $HOME.
  set_tests_properties(${name} PROPERTIES TIMEOUT 600
    ENVIRONMENT "NPR_CACHE_DIR=${CMAKE_CURRENT_BINARY_DIR}/mesh-cache")
endfunction()

npr_test(test_spec)
npr_test(test_stats)
npr_test(test_compare)
npr_test(test_csv)
npr_test(test_mesh)
npr_test(test_shapes)
npr_test(test_backend)
npr_test(test_render)
npr_test(test_capture)
npr_test(test_derive)
npr_test(test_cli)
npr_test(test_stability)
npr_test(test_pareto)
npr_test(test_tone)
npr_test(test_silhouette)
npr_test(test_lines)
npr_test(test_sil_gpu)
npr_test(test_sil_random)
npr_test(test_sil_tree)
npr_test(test_pencil_bins)
npr_test(test_pencil_tex)
npr_test(test_pencil)
npr_test(test_bad_input)

# test_cli also runs the real binary, to kill it mid-run.
target_compile_definitions(test_cli PRIVATE NPR_BINARY="$<TARGET_FILE:nprbench>")
add_dependencies(test_cli nprbench)
# test_bad_input runs it on every case of the bad-input corpus.
target_compile_definitions(test_bad_input PRIVATE
  NPR_BINARY="$<TARGET_FILE:nprbench>")
add_dependencies(test_bad_input nprbench)

# Not a test: the bare GL loop that the harness's own cost is measured
# against (README, benchmarking notes).
add_executable(npr_bare_loop bare_loop.c)
target_link_libraries(npr_bare_loop PRIVATE npr)
target_compile_options(npr_bare_loop PRIVATE ${NPR_WARNINGS})
