# libFuzzer targets (NPR_FUZZ=ON, clang only): the suite/spec parser,
# mesh import plus preparation, and the run-directory readers, from
# bytes. fuzz_<name>_60s is the bounded run that the test suite includes
# (through tests/' fuzz_smoke); the fuzz-long target runs each for 30
# minutes.
set(NPR_FUZZ_LINK -fsanitize=fuzzer,address,undefined)

# npr_fuzz(NAME LONG_SECONDS RUNS [FLAG...]): fuzz_NAME from fuzz_NAME.c,
# RUNS inputs in the bounded run; FLAGs go to libFuzzer in both runs.
function(npr_fuzz name seconds_long runs)
  add_executable(fuzz_${name} fuzz_${name}.c)
  target_link_libraries(fuzz_${name} PRIVATE npr)
  target_compile_options(fuzz_${name} PRIVATE ${NPR_WARNINGS}
    ${NPR_FUZZ_COMPILE})
  target_link_options(fuzz_${name} PRIVATE ${NPR_FUZZ_LINK})
  set(dict)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${name}_dict.c)
    # The dictionary is <name>.dict's tokens and the names the build's
    # tables hold, which <name>_dict.c appends, so that a new key or
    # variant needs no edit to a list here.
    add_executable(${name}_dict ${name}_dict.c)
    target_link_libraries(${name}_dict PRIVATE npr)
    target_compile_options(${name}_dict PRIVATE ${NPR_WARNINGS}
      ${NPR_FUZZ_COMPILE})
    # The library is built for fuzzing; the sanitizers' runtimes stand in
    # for libFuzzer's coverage hooks.
    target_link_options(${name}_dict PRIVATE -fsanitize=address,undefined)
    set(out ${CMAKE_CURRENT_BINARY_DIR}/${name}.dict)
    add_custom_command(OUTPUT ${out}
      COMMAND ${name}_dict ${CMAKE_CURRENT_SOURCE_DIR}/${name}.dict > ${out}
      DEPENDS ${name}_dict ${CMAKE_CURRENT_SOURCE_DIR}/${name}.dict
      VERBATIM)
    add_custom_target(${name}_dict_file ALL DEPENDS ${out})
    set(dict -dict=${out})
  elseif(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${name}.dict)
    set(dict -dict=${CMAKE_CURRENT_SOURCE_DIR}/${name}.dict)
  endif()
  set(run ${CMAKE_CURRENT_SOURCE_DIR}/run.sh $<TARGET_FILE:fuzz_${name}>
      ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  # A fixed seed and a fixed number of inputs (about 60 s on a 2-core
  # machine; 120 s at most), so that CI tries the same inputs every time on
  # any machine: a find there is a bug to fix, not the luck of the draw.
  # fuzz-long draws afresh.
  add_test(NAME fuzz_${name}_60s
    COMMAND ${run} ${CMAKE_CURRENT_BINARY_DIR}/${name}-60s 120 -seed=1
      -runs=${runs} ${dict} ${ARGN})
  set_tests_properties(fuzz_${name}_60s PROPERTIES TIMEOUT 180)
  # Inputs that once crashed, replayed: each must now run clean.
  file(GLOB crashes ${CMAKE_SOURCE_DIR}/tests/data/fuzz-crashes/${name}/*)
  if(crashes)
    add_test(NAME fuzz_${name}_crashes COMMAND fuzz_${name} ${crashes})
    set_tests_properties(fuzz_${name}_crashes PROPERTIES TIMEOUT 120
      ENVIRONMENT
      "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp")
  endif()
  set(long_${name} ${run} ${CMAKE_CURRENT_BINARY_DIR}/${name}-long
      ${seconds_long} ${dict} ${ARGN} PARENT_SCOPE)
endfunction()

# The third argument: the inputs of the bounded run (fuzz/README.md).
npr_fuzz(spec 1800 6000)
npr_fuzz(mesh 1800 1000)
# The readers warn on stderr (a torn last line, no env.json) at every
# input: -close_fd_mask=2 drops the program's stderr, not libFuzzer's or
# a sanitizer's report (fuzz/README.md).
npr_fuzz(rundir 1800 30000 -close_fd_mask=2)
# One after the other: each run uses every core libFuzzer is given (one).
add_custom_target(fuzz-long COMMAND ${long_spec} COMMAND ${long_mesh}
  COMMAND ${long_rundir}
  DEPENDS fuzz_spec fuzz_mesh fuzz_rundir USES_TERMINAL VERBATIM)
