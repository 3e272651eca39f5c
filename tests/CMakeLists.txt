# Unit and integration tests (cmocka under CTest). None needs a GPU: the
# GL tests run on llvmpipe through EGL surfaceless and OSMesa.
if(NPR_SANITIZE)
  # A stack frame in nprbench's own sources or binaries, as LeakSanitizer
  # prints it with debug information ("in f /src/x.c:12") or without
  # ("in f (/src/build/tests/t+0x34)").
  string(REGEX REPLACE "([][+.*()^$?|\\\\])" "\\\\\\1" NPR_SOURCE_RE
    "${CMAKE_SOURCE_DIR}")
  set(NPR_OWN_FRAME_RE "#[0-9]+ 0x[0-9a-f]+ in [^ ]+ [(]?${NPR_SOURCE_RE}/")
  set(NPR_SANITIZER_ENV
    "ASAN_OPTIONS=detect_leaks=1:allocator_may_return_null=1"
    "LSAN_OPTIONS=exitcode=0:print_suppressions=0:suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp"
    "UBSAN_OPTIONS=print_stacktrace=1")
endif()

# npr_test(NAME [COMMAND PREFIX...]): the prefix (xvfb-run for the viewer's
# tests) runs before the test binary.
function(npr_test name)
  add_executable(${name} ${name}.c)
  target_link_libraries(${name} PRIVATE npr PkgConfig::CMOCKA)
  target_compile_options(${name} PRIVATE ${NPR_WARNINGS})
  target_compile_definitions(${name} PRIVATE
    NPR_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
    NPR_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/tmp")
  add_test(NAME ${name} COMMAND ${ARGN} $<TARGET_FILE:${name}>)
  # The tests keep their mesh cache in the build tree, not in $HOME.
  set(env "NPR_CACHE_DIR=${CMAKE_CURRENT_BINARY_DIR}/mesh-cache"
    ${NPR_SANITIZER_ENV})
  set_tests_properties(${name} PROPERTIES TIMEOUT 600 ENVIRONMENT "${env}")
  if(NPR_SANITIZE)
    # Leaks do not set the exit status (the GL drivers keep memory until
    # exit, some of it in modules unloaded by then, which no suppression
    # can name); a leak whose stack reaches nprbench's own code fails the
    # test through its output instead.
    set_tests_properties(${name} PROPERTIES FAIL_REGULAR_EXPRESSION
      "${NPR_OWN_FRAME_RE}")
  endif()
endfunction()

npr_test(test_spec)
npr_test(test_camera)
npr_test(test_stats)
npr_test(test_compare)
npr_test(test_image_sheet)
npr_test(test_csv)
npr_test(test_mesh)
npr_test(test_mesh_distance)
npr_test(test_shapes)
npr_test(test_analytic)
npr_test(test_ellipsoid)
npr_test(test_ridge_truth)
npr_test(test_backend)
npr_test(test_render)
npr_test(test_capture)
npr_test(test_derive)
npr_test(test_mesh_cache)
# It forges checksums, to show what they are and what they catch.
target_link_libraries(test_mesh_cache PRIVATE PkgConfig::XXHASH)
npr_test(test_derived)
npr_test(test_glsl)
# It checks env.json's hashes against XXH3 computed here.
target_link_libraries(test_glsl PRIVATE PkgConfig::XXHASH)
npr_test(test_scorers)
npr_test(test_lod)
npr_test(test_cli)
npr_test(test_stability)
npr_test(test_pareto)
npr_test(test_tone)
npr_test(test_tone_repro)
npr_test(test_silhouette)
npr_test(test_lines)
npr_test(test_suggestive)
npr_test(test_sil_gpu)
npr_test(test_suggestive_gpu)
npr_test(test_apparent_gpu)
npr_test(test_sil_random)
npr_test(test_sil_tree)
npr_test(test_sil_grazing)
npr_test(test_pencil_bins)
npr_test(test_pencil_tex)
npr_test(test_pencil)
npr_test(test_pencil_cache)
npr_test(test_report)
npr_test(test_old_runs)
npr_test(test_run_dir_faults)
npr_test(test_ratios)
npr_test(test_extremes)
npr_test(test_shard)
npr_test(test_bad_input)
npr_test(test_registry)
npr_test(test_family)
npr_test(test_ab)
npr_test(test_curvature)
npr_test(test_ridges)
npr_test(test_ridge_variants)
npr_test(test_ridges_gpu)
npr_test(test_apparent)
npr_test(test_disk_full)

# The viewer's tests, under a virtual X display (harness/setup.sh installs
# xvfb, xdotool and imagemagick with the viewer's packages).
if(NPR_HAVE_VIEWER)
  find_program(XVFB_RUN xvfb-run)
  if(NOT XVFB_RUN)
    message(FATAL_ERROR "the viewer is built but xvfb-run is missing: run "
                        "harness/setup.sh (apt-get install xvfb)")
  endif()
  set(NPR_XVFB ${XVFB_RUN} -a -s "-screen 0 1024x768x24")
  npr_test(test_view ${NPR_XVFB})
  target_link_libraries(test_view PRIVATE npr_viewer)
  # the real window, with keys sent through XTEST
  find_package(Python3 REQUIRED COMPONENTS Interpreter)
  add_test(NAME view_window COMMAND ${NPR_XVFB} ${Python3_EXECUTABLE}
    ${CMAKE_CURRENT_SOURCE_DIR}/test_view_window.py $<TARGET_FILE:nprbench>)
  set_tests_properties(view_window PROPERTIES TIMEOUT 300 ENVIRONMENT
    "NPR_CACHE_DIR=${CMAKE_CURRENT_BINARY_DIR}/mesh-cache;${NPR_SANITIZER_ENV}")
  if(NPR_SANITIZE) # as npr_test: a leak reaching our own code fails it
    set_tests_properties(view_window PROPERTIES FAIL_REGULAR_EXPRESSION
      "${NPR_OWN_FRAME_RE}")
  endif()
  # Two `xvfb-run -a` starting at once can pick the same display number:
  # ctest -j runs the two tests one after the other.
  set_tests_properties(test_view view_window PROPERTIES RESOURCE_LOCK xvfb)
endif()

# test_cli also runs the real binary, to kill it mid-run.
target_compile_definitions(test_cli PRIVATE NPR_BINARY="$<TARGET_FILE:nprbench>")
add_dependencies(test_cli nprbench)
# test_shard runs it through GNU parallel, two shards at once.
target_compile_definitions(test_shard PRIVATE NPR_BINARY="$<TARGET_FILE:nprbench>")
add_dependencies(test_shard nprbench)
# test_bad_input runs it on every case of the bad-input corpus.
target_compile_definitions(test_bad_input PRIVATE
  NPR_BINARY="$<TARGET_FILE:nprbench>")
add_dependencies(test_bad_input nprbench)
# test_extension runs a cell of the test-only extensions with it.
npr_test(test_extension)
target_compile_definitions(test_extension PRIVATE
  NPR_BINARY="$<TARGET_FILE:nprbench>")
add_dependencies(test_extension nprbench)
# test_resume kills the binary and resumes its runs.
npr_test(test_resume)
target_compile_definitions(test_resume PRIVATE
  NPR_BINARY="$<TARGET_FILE:nprbench>")
add_dependencies(test_resume nprbench)
# about 45 s in Release; several times that under ASan on a loaded machine
set_tests_properties(test_resume PROPERTIES TIMEOUT 1500)
# test_disk_full runs it under a file size limit.
target_compile_definitions(test_disk_full PRIVATE
  NPR_BINARY="$<TARGET_FILE:nprbench>")
add_dependencies(test_disk_full nprbench)
# test_ab times the binary against itself.
target_compile_definitions(test_ab PRIVATE NPR_BINARY="$<TARGET_FILE:nprbench>")
add_dependencies(test_ab nprbench)

# Not a test: the bare GL loop that the harness's own cost is measured
# against (docs/benchmarking.md).
add_executable(npr_bare_loop bare_loop.c)
target_link_libraries(npr_bare_loop PRIVATE npr)
target_compile_options(npr_bare_loop PRIVATE ${NPR_WARNINGS})

# The libFuzzer tree that harness/setup.sh builds with clang (fuzz/): its
# bounded runs (about 60 s a target) and crash replays, as one test. It
# builds that tree first, so a changed library is what gets fuzzed.
set(NPR_FUZZ_DIR ${CMAKE_SOURCE_DIR}/build-fuzz CACHE PATH
    "libFuzzer build tree whose fuzz_ tests fuzz_smoke runs")
if(NOT NPR_SANITIZE AND EXISTS ${NPR_FUZZ_DIR}/CTestTestfile.cmake)
  add_test(NAME fuzz_smoke COMMAND sh -c
    "cmake --build \"$1\" && ctest --test-dir \"$1\" -R fuzz_ --output-on-failure"
    sh ${NPR_FUZZ_DIR})
  set_tests_properties(fuzz_smoke PROPERTIES TIMEOUT 600)
endif()
npr_test(test_depth)

# The run report's page in headless Chromium (tests/test_report_html.py): a
# small real run, then its report/index.html's images, console, links and
# cells table, and `nprbench report` with no gnuplot on PATH. It prints the
# binary's output, so the sanitizer build's leak check reads it too.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME report_html COMMAND ${Python3_EXECUTABLE}
  ${CMAKE_CURRENT_SOURCE_DIR}/test_report_html.py $<TARGET_FILE:nprbench>
  ${CMAKE_CURRENT_BINARY_DIR}/tmp/report_html)
set(env "NPR_CACHE_DIR=${CMAKE_CURRENT_BINARY_DIR}/mesh-cache"
  ${NPR_SANITIZER_ENV})
set_tests_properties(report_html PROPERTIES TIMEOUT 600 ENVIRONMENT "${env}")
if(NPR_SANITIZE)
  set_tests_properties(report_html PROPERTIES FAIL_REGULAR_EXPRESSION
    "${NPR_OWN_FRAME_RE}")
endif()

# The library's layers (tests/check_layering.py): the folders include each
# other only as their targets in CMakeLists.txt link each other, with no
# loop; and the checker itself fails a fake tree that includes upwards.
add_test(NAME layering COMMAND ${Python3_EXECUTABLE}
  ${CMAKE_CURRENT_SOURCE_DIR}/check_layering.py ${CMAKE_SOURCE_DIR})
add_test(NAME layering_self_test COMMAND ${Python3_EXECUTABLE}
  ${CMAKE_CURRENT_SOURCE_DIR}/check_layering.py --self-test)
# No source file over 900 lines and no function over 150, outside tests/
# and fuzz/ (tests/check_length.py; no exceptions).
add_test(NAME length COMMAND ${Python3_EXECUTABLE}
  ${CMAKE_CURRENT_SOURCE_DIR}/check_length.py ${CMAKE_SOURCE_DIR})
npr_test(test_line_ref)
target_compile_definitions(test_line_ref PRIVATE
  NPR_BINARY="$<TARGET_FILE:nprbench>")
add_dependencies(test_line_ref nprbench)

# Installed like other tools (tests/test_install.sh): `cmake --install`
# and the .deb (cpack), each tree away from the source tree, running a
# suite; and bash's completion (tests/test_completion.sh).
add_test(NAME install COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_install.sh
  ${CMAKE_BINARY_DIR} ${PROJECT_VERSION} $<TARGET_FILE:nprbench>)
set_tests_properties(install PROPERTIES TIMEOUT 600 ENVIRONMENT
  "${NPR_SANITIZER_ENV}")
add_test(NAME completion COMMAND bash
  ${CMAKE_CURRENT_SOURCE_DIR}/test_completion.sh $<TARGET_FILE:nprbench>
  ${CMAKE_SOURCE_DIR}/harness/nprbench.bash)
set_tests_properties(completion PROPERTIES TIMEOUT 300 ENVIRONMENT
  "${NPR_SANITIZER_ENV}")
if(NPR_SANITIZE) # as npr_test: a leak reaching our own code fails them
  set_tests_properties(install completion PROPERTIES FAIL_REGULAR_EXPRESSION
    "${NPR_OWN_FRAME_RE}")
endif()

# Plugins (include/nprbench/plugin.h) for test_plugin, built as a plugin
# author builds one: against the public header alone (nprbench::plugin,
# the installed package's target), linking nothing of nprbench's.
add_library(test_plugin_ok MODULE plugin_ok.c)
add_library(test_plugin_bad_abi MODULE plugin_bad.c)
target_compile_definitions(test_plugin_bad_abi PRIVATE PLUGIN_BAD_ABI=1)
add_library(test_plugin_dup MODULE plugin_bad.c)
target_compile_definitions(test_plugin_dup PRIVATE PLUGIN_DUP=1)
add_library(test_plugin_ctor MODULE plugin_bad.c)
target_compile_definitions(test_plugin_ctor PRIVATE PLUGIN_CTOR=1)
set(NPR_TEST_PLUGINS test_plugin_ok test_plugin_bad_abi test_plugin_dup
  test_plugin_ctor)
foreach(p ${NPR_TEST_PLUGINS})
  target_link_libraries(${p} PRIVATE nprbench::plugin)
  target_include_directories(${p} PRIVATE ${GLCOREARB_INCLUDE_DIR})
  target_compile_options(${p} PRIVATE -Wall -Wextra -Wno-unused-parameter)
  set_target_properties(${p} PROPERTIES PREFIX "")
  # as an author's plugin is: not instrumented (UBSan would report
  # plugin_ok.c's deliberate NULL write instead of letting it fault)
  if(NPR_SANITIZE)
    target_compile_options(${p} PRIVATE -fno-sanitize=all)
    target_link_options(${p} PRIVATE -fno-sanitize=all)
  endif()
endforeach()
# test_plugin also installs this build (component dev) and builds
# examples/plugin against it, out of tree.
npr_test(test_plugin)
target_compile_definitions(test_plugin PRIVATE
  NPR_BINARY="$<TARGET_FILE:nprbench>"
  NPR_BUILD_DIR="${CMAKE_BINARY_DIR}" NPR_SOURCE="${CMAKE_SOURCE_DIR}"
  PLUGIN_OK="$<TARGET_FILE:test_plugin_ok>"
  PLUGIN_BAD_ABI="$<TARGET_FILE:test_plugin_bad_abi>"
  PLUGIN_DUP="$<TARGET_FILE:test_plugin_dup>"
  PLUGIN_CTOR="$<TARGET_FILE:test_plugin_ctor>")
add_dependencies(test_plugin nprbench ${NPR_TEST_PLUGINS})
if(NPR_HAVE_VIEWER) # it also opens the viewer on a plugin variant
  target_compile_definitions(test_plugin PRIVATE NPR_XVFB_RUN="${XVFB_RUN}")
  set_tests_properties(test_plugin PROPERTIES RESOURCE_LOCK xvfb)
endif()

# The documentation (tests/check_links.py): every relative link and
# #anchor of README.md, docs/ and the other Markdown files leads to a file
# and heading that exist, README.md stays short, and its test command is
# the one .ci/run runs; and the checker itself finds each kind of broken
# link in a fake tree.
add_test(NAME links COMMAND ${Python3_EXECUTABLE}
  ${CMAKE_CURRENT_SOURCE_DIR}/check_links.py ${CMAKE_SOURCE_DIR})
add_test(NAME links_self_test COMMAND ${Python3_EXECUTABLE}
  ${CMAKE_CURRENT_SOURCE_DIR}/check_links.py --self-test)
# The README's marked copy-paste blocks (tests/test_readme.py), each in a
# fresh directory with this build's nprbench first on PATH; and the
# runner itself on blocks that pass and fail.
add_test(NAME readme COMMAND ${Python3_EXECUTABLE}
  ${CMAKE_CURRENT_SOURCE_DIR}/test_readme.py $<TARGET_FILE:nprbench>
  ${CMAKE_SOURCE_DIR}/README.md --tmp ${CMAKE_CURRENT_BINARY_DIR}/tmp/readme)
set_tests_properties(readme PROPERTIES TIMEOUT 900 ENVIRONMENT
  "NPR_CACHE_DIR=${CMAKE_CURRENT_BINARY_DIR}/mesh-cache;${NPR_SANITIZER_ENV}")
if(NPR_SANITIZE) # as npr_test: a leak reaching our own code fails it
  set_tests_properties(readme PROPERTIES FAIL_REGULAR_EXPRESSION
    "${NPR_OWN_FRAME_RE}")
endif()
add_test(NAME readme_self_test COMMAND ${Python3_EXECUTABLE}
  ${CMAKE_CURRENT_SOURCE_DIR}/test_readme.py --self-test)
