cmake_minimum_required(VERSION 3.25)
project(nprbench VERSION 0.1 LANGUAGES C CXX)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
set(CMAKE_CXX_STANDARD 17)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# ASan + UBSan for the library, the binary and every test (BUILD_DIR=build-asan
# NPR_SANITIZE=ON harness/setup.sh; .ci/run runs its tests too). UBSan stops
# at the first report, so a test that trips it fails.
option(NPR_SANITIZE "build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
if(NPR_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
  add_compile_definitions(NPR_SANITIZE=1)
endif()

find_package(PkgConfig REQUIRED)
pkg_check_modules(EGL REQUIRED IMPORTED_TARGET egl)
pkg_check_modules(OSMESA IMPORTED_TARGET osmesa)
pkg_check_modules(CGLM REQUIRED IMPORTED_TARGET cglm)
pkg_check_modules(ASSIMP REQUIRED IMPORTED_TARGET assimp)
pkg_check_modules(CMOCKA REQUIRED IMPORTED_TARGET cmocka)
# The mesh cache's checksums (harness/mesh_cache.h).
pkg_check_modules(XXHASH REQUIRED IMPORTED_TARGET libxxhash)
find_package(meshoptimizer REQUIRED)
# pkg-config, not find_package: Debian 12's OpenImageIOConfig.cmake requires the
# command-line tools of openimageio-tools, which the project does not need.
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)
find_path(GLCOREARB_INCLUDE_DIR GL/glcorearb.h REQUIRED)
find_library(MATH_LIBRARY m)

option(NPR_FUZZ "libFuzzer build: the npr library and fuzz/ only (clang)" OFF)
if(NPR_FUZZ AND NOT CMAKE_C_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "NPR_FUZZ needs clang (CC=clang CXX=clang++), not "
                      "${CMAKE_C_COMPILER_ID}")
endif()

set(NPR_WARNINGS -Wall -Wextra -Wshadow -Wstrict-prototypes
    -Wmissing-prototypes -Wno-unused-parameter)
if(CMAKE_C_COMPILER_ID STREQUAL "GNU")
  # Truncating long names into fixed fields with snprintf is deliberate
  # (clang has no such warning, nor the option).
  list(APPEND NPR_WARNINGS -Wno-format-truncation)
endif()

# The library in four layers, one folder each, from the bottom up. Each
# links only layers below it and has only its own folder as include
# directory (it sees those below through their links), so that an
# #include of a header from a layer above, or from one it does not link,
# fails to build. These links are the one statement of what may include
# what: the `layering` test (tests/check_layering.py) reads them here.
#   npr_algorithms  algorithms/: plain C on mesh data, the GL dispatch table
#   npr_results     results/: metrics, statistics, the runs.csv schema,
#                   tables, reports
#   npr_variants    variants/: the variant interface, what a variant draws
#                   with (GPU mesh, typed parameters), the variants
#   npr_harness     harness/: backends, models, camera paths, the runner,
#                   capture, the command line
# `npr` is all four, so that the binary, the tests and fuzz/ drive the
# same code.
if(NPR_FUZZ)
  # UB aborts rather than printing and going on, so libFuzzer sees it.
  set(NPR_FUZZ_COMPILE -fsanitize=fuzzer-no-link,address,undefined
      -fno-sanitize-recover=undefined)
endif()
function(npr_layer_options target)
  target_compile_options(${target} PRIVATE
    $<$<COMPILE_LANGUAGE:C>:${NPR_WARNINGS}>)
  if(NPR_FUZZ)
    target_compile_options(${target} PRIVATE ${NPR_FUZZ_COMPILE})
  endif()
endfunction()

# Every file in algorithms/ (a new technique is its file there), as in
# variants/ below; CONFIGURE_DEPENDS re-globs at build time.
file(GLOB NPR_ALGORITHM_SOURCES CONFIGURE_DEPENDS algorithms/*.c)
add_library(npr_algorithms STATIC ${NPR_ALGORITHM_SOURCES})
target_include_directories(npr_algorithms PUBLIC algorithms
  ${GLCOREARB_INCLUDE_DIR})
target_compile_definitions(npr_algorithms PUBLIC
  _POSIX_C_SOURCE=200809L
  NPR_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  NPR_BUILD_TYPE="${CMAKE_BUILD_TYPE}"
  NPR_COMPILER="${CMAKE_C_COMPILER_ID} ${CMAKE_C_COMPILER_VERSION}")
# silhouette.tree searches with a second thread.
find_package(Threads REQUIRED)
target_link_libraries(npr_algorithms PUBLIC PkgConfig::CGLM
  meshoptimizer::meshoptimizer ${MATH_LIBRARY} Threads::Threads)
npr_layer_options(npr_algorithms)
# silhouette.tree decides its edges with a copy of npr_sil_test_d's
# arithmetic: without fused multiply-adds in either (as -march= could
# allow), their signs are the same bit for bit.
set_source_files_properties(algorithms/silhouette.c
  algorithms/silhouette_tree.c algorithms/silhouette_tree_find.c
  PROPERTIES COMPILE_OPTIONS -ffp-contract=off)

add_library(npr_results STATIC
  results/cell_family.c
  results/compare.c
  results/compare_run.c
  results/atomic_file.c
  results/csv.c
  results/env.c
  results/json.c
  results/labels.c
  results/merge.c
  results/pareto.c
  results/ratios.c
  results/report.c
  results/report_cells.c
  results/report_doc.c
  results/report_frame_times.c
  results/report_plot.c
  results/report_problems.c
  results/report_run.c
  results/report_scaling.c
  results/report_seed.c
  results/report_sheets.c
  results/report_stability.c
  results/report_tradeoff.c
  results/runs_csv.c
  results/runs_metrics.c
  results/run_dir.c
  results/sil_score.c
  results/spec_text.c
  results/stability.c
  results/stats.c
  results/table.c
  results/tone_repro.c
  results/image_oiio.cpp
)
target_include_directories(npr_results PUBLIC results)
target_link_libraries(npr_results PUBLIC npr_algorithms PkgConfig::OIIO)
# The revision the binary is built from (env.json's binary_revision): a
# C file rewritten at every build when the revision changed
# (cmake/revision.cmake), so only it recompiles.
set(NPR_REVISION_C ${CMAKE_BINARY_DIR}/generated/npr_revision.c)
add_custom_target(npr_revision
  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_SOURCE_DIR} -DOUT=${NPR_REVISION_C}
          -P ${CMAKE_SOURCE_DIR}/cmake/revision.cmake
  BYPRODUCTS ${NPR_REVISION_C}
  COMMENT "binary revision")
target_sources(npr_results PRIVATE ${NPR_REVISION_C})
add_dependencies(npr_results npr_revision)
npr_layer_options(npr_results)

# Every file in variants/ (a new variant is its file there and its line in
# variants/variant_list.h); CONFIGURE_DEPENDS re-globs at build time.
file(GLOB NPR_VARIANT_SOURCES CONFIGURE_DEPENDS variants/*.c)
add_library(npr_variants STATIC ${NPR_VARIANT_SOURCES})
# include/: the installed plugin interface, which variants/plugin_variant.c
# adapts (<nprbench/plugin.h>, below).
target_include_directories(npr_variants PUBLIC variants include)
target_link_libraries(npr_variants PUBLIC npr_algorithms)
npr_layer_options(npr_variants)

# Every backend file (a new backend is harness/backend_NAME.c and its line
# in NPR_BACKEND_KINDS, harness/backend.h).
file(GLOB NPR_BACKEND_SOURCES CONFIGURE_DEPENDS harness/backend_*.c)
# Every capture scorer (a new one is harness/score_NAME.c and its line in
# harness/scorer_list.h).
file(GLOB NPR_SCORER_SOURCES CONFIGURE_DEPENDS harness/score_*.c)
add_library(npr_harness STATIC
  ${NPR_BACKEND_SOURCES}
  ${NPR_SCORER_SOURCES}
  harness/ab.c
  harness/ab_keys.c
  harness/backend.c
  harness/camera.c
  harness/capture.c
  harness/cell_files.c
  harness/cell_plan.c
  harness/cell_result.c
  harness/cli.c
  harness/complete.c
  harness/flight.c
  harness/fs.c
  harness/isolate.c
  harness/lod.c
  harness/malloc_tuning.c
  harness/mesh_cache.c
  harness/model.c
  harness/model_cache.c
  harness/paths.c
  harness/plugin.c
  harness/resume.c
  harness/run.c
  harness/runner.c
  harness/run_table.c
  harness/runs_row.c
  harness/shapes.c
  harness/spec.c
  harness/spec_variants.c
  harness/spec_truth.c
  harness/unit_merge.c
)
target_include_directories(npr_harness PUBLIC harness)
target_link_libraries(npr_harness PUBLIC npr_variants npr_results
  npr_algorithms PkgConfig::EGL PkgConfig::ASSIMP)
target_link_libraries(npr_harness PRIVATE PkgConfig::XXHASH ${CMAKE_DL_LIBS})
if(OSMESA_FOUND)
  target_link_libraries(npr_harness PUBLIC PkgConfig::OSMESA)
  target_compile_definitions(npr_harness PUBLIC NPR_HAVE_OSMESA=1)
else()
  message(WARNING "libOSMesa not found: the osmesa backend will report "
                  "that it was not built (install libosmesa6-dev)")
endif()
npr_layer_options(npr_harness)
# Where the binary finds its suites (harness/paths.h): the source tree from
# the build tree, else share/nprbench beside its bin/ folder, as the path
# from one to the other; and the version `nprbench --version` names. For
# these files alone, so that only they recompile when these change.
include(GNUInstallDirs)
file(RELATIVE_PATH NPR_INSTALL_DATA_REL ${CMAKE_INSTALL_FULL_BINDIR}
     ${CMAKE_INSTALL_FULL_DATADIR}/nprbench)
set_property(SOURCE harness/paths.c APPEND PROPERTY COMPILE_DEFINITIONS
  NPR_BINARY_DIR="${CMAKE_BINARY_DIR}"
  NPR_INSTALL_DATA_REL="${NPR_INSTALL_DATA_REL}")
set_property(SOURCE harness/cli.c APPEND PROPERTY COMPILE_DEFINITIONS
  NPR_VERSION="${PROJECT_VERSION}")

add_library(npr INTERFACE)
target_link_libraries(npr INTERFACE npr_harness npr_variants npr_results
  npr_algorithms)

enable_testing()
if(NPR_FUZZ)
  add_subdirectory(fuzz)
  return()
endif()

# The viewer, a fifth layer on top (viewer/): `nprbench view`. With GLFW 3
# and Dear ImGui it opens a window; without them the rest still builds and
# view_missing.c says that this build has no viewer.
pkg_check_modules(GLFW IMPORTED_TARGET glfw3)
pkg_check_modules(IMGUI IMPORTED_TARGET imgui)
add_library(npr_viewer STATIC)
target_include_directories(npr_viewer PUBLIC viewer)
target_link_libraries(npr_viewer PUBLIC npr_harness)
if(GLFW_FOUND AND IMGUI_FOUND)
  target_sources(npr_viewer PRIVATE
    viewer/view.c
    viewer/view_actions.c
    viewer/view_cell.c
    viewer/view_panel.cpp
    viewer/view_panel_model.c
    viewer/view_script.c
    viewer/view_stability.c
  )
  # Dear ImGui's OpenGL 3 backend loads GL itself, through libGL.
  find_package(Threads REQUIRED)
  target_link_libraries(npr_viewer PRIVATE PkgConfig::GLFW PkgConfig::IMGUI
    GL ${CMAKE_DL_LIBS} Threads::Threads)
  set(NPR_HAVE_VIEWER 1)
else()
  target_sources(npr_viewer PRIVATE viewer/view_missing.c)
  message(WARNING "GLFW 3 or Dear ImGui not found: `nprbench view` will say "
                  "that this build has no viewer (install libglfw3-dev "
                  "libimgui-dev libstb-dev)")
endif()
npr_layer_options(npr_viewer)

add_executable(nprbench app/main.c)
target_link_libraries(nprbench PRIVATE npr npr_viewer)
target_compile_options(nprbench PRIVATE ${NPR_WARNINGS})

# `cmake --install build --prefix PREFIX`: the binary, the suites it finds
# beside itself (harness/paths.h) and bash's completion. The shaders are
# compiled into the binary.
install(TARGETS nprbench RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY harness/suites/
  DESTINATION ${CMAKE_INSTALL_DATADIR}/nprbench/suites
  FILES_MATCHING PATTERN "*.suite")
install(FILES harness/nprbench.bash
  DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions
  RENAME nprbench)
# ---- Installed: the plugin interface --------------------------------------
# What a plugin built outside the tree compiles against (include/nprbench/
# plugin.h, self-contained): the header, a pkg-config file (nprbench.pc:
# Cflags only; a plugin links nothing of nprbench's, nor GL) and a CMake
# package (find_package(nprbench) gives nprbench::plugin, an INTERFACE
# target of the include directory). All in the install component `dev`,
# so `cmake --install BUILD --component dev` installs just these.
# examples/plugin/ is a plugin built against them.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
add_library(nprbench_plugin INTERFACE)
add_library(nprbench::plugin ALIAS nprbench_plugin)
set_target_properties(nprbench_plugin PROPERTIES EXPORT_NAME plugin)
target_include_directories(nprbench_plugin INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
install(DIRECTORY include/nprbench DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
  COMPONENT dev)
install(TARGETS nprbench_plugin EXPORT nprbenchTargets COMPONENT dev)
set(NPR_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/nprbench)
install(EXPORT nprbenchTargets NAMESPACE nprbench::
  DESTINATION ${NPR_CMAKE_DIR} COMPONENT dev)
# the header's NPR_PLUGIN_ABI, for the package's nprbench_PLUGIN_ABI
file(STRINGS include/nprbench/plugin.h NPR_PLUGIN_ABI
  REGEX "^#define NPR_PLUGIN_ABI [0-9]+$")
string(REGEX REPLACE ".* " "" NPR_PLUGIN_ABI "${NPR_PLUGIN_ABI}")
configure_package_config_file(cmake/nprbenchConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/nprbenchConfig.cmake
  INSTALL_DESTINATION ${NPR_CMAKE_DIR})
write_basic_package_version_file(
  ${CMAKE_CURRENT_BINARY_DIR}/nprbenchConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/nprbenchConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/nprbenchConfigVersion.cmake
  DESTINATION ${NPR_CMAKE_DIR} COMPONENT dev)
# The .pc finds its prefix from where it lies (${pcfiledir}), so that an
# install under any --prefix (or a .deb's root) is found as it is.
file(RELATIVE_PATH NPR_PC_TO_PREFIX "/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/")
configure_file(cmake/nprbench.pc.in ${CMAKE_CURRENT_BINARY_DIR}/nprbench.pc
  @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/nprbench.pc
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig COMPONENT dev)
# ---- end of the plugin interface's install ---------------------------------

# A .deb of that: cpack --config build/CPackConfig.cmake -G DEB -B DIR.
# dpkg-shlibdeps (dpkg-dev) fills Depends from the libraries the binary
# links; what it loads at run time (EGL's Mesa vendor library, llvmpipe,
# and libGL, which the viewer's GL loader opens) is named by hand, and
# what only some commands use is
# recommended: the `standard` model set's models, the contact sheets'
# font, the report's plots.
set(CPACK_PACKAGE_NAME nprbench)
set(CPACK_PACKAGE_VENDOR "nprbench")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
  "benchmarking harness for non-photorealistic rendering")
set(NPR_PACKAGE_CONTACT "nprbench maintainers <maintainers@nprbench.invalid>"
  CACHE STRING "the .deb's Maintainer")
set(CPACK_PACKAGE_CONTACT "${NPR_PACKAGE_CONTACT}")
set(CPACK_GENERATOR DEB)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "libegl-mesa0, libgl1-mesa-dri, libgl1")
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS
  "glmark2-data, assimp-testmodels, fonts-dejavu-core, gnuplot-nox")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
# cpack and `make install` package what was built, as `cmake --install`
# does, without building first: so tests/test_install.sh, under CTest,
# never relinks binaries other tests are running.
set(CMAKE_SKIP_INSTALL_ALL_DEPENDENCY ON)
include(CPack)

add_subdirectory(tests)
