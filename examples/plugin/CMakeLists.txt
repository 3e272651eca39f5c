# A sample nprbench plugin (hemi.c: hemisphere lighting), built outside
# nprbench's tree against an installed nprbench:
#
#   cmake --install BUILD --prefix PREFIX            # in nprbench's tree
#   cmake -S examples/plugin -B build-plugin -DCMAKE_PREFIX_PATH=PREFIX
#   cmake --build build-plugin
#   nprbench run --plugin build-plugin/example_hemi.so \
#       -b 'model=bunny:shade=example.hemi,gooch.vertex:ratio_base=gooch.vertex:frames=60:captures=4'
#
# Without CMake, pkg-config gives the same include directory:
#   cc -O2 -shared -fPIC $(pkg-config --cflags nprbench) -o example_hemi.so hemi.c
# (PKG_CONFIG_PATH=PREFIX/lib/pkgconfig for a PREFIX pkg-config does not
# search.) A plugin links nothing of nprbench's, nor GL.
cmake_minimum_required(VERSION 3.16)
project(nprbench_example_plugin LANGUAGES C)

find_package(nprbench REQUIRED)

add_library(example_hemi MODULE hemi.c)
target_link_libraries(example_hemi PRIVATE nprbench::plugin)
# example_hemi.so, as --plugin names it (no "lib" prefix)
set_target_properties(example_hemi PROPERTIES PREFIX "" C_STANDARD 11
  C_VISIBILITY_PRESET hidden)
target_compile_options(example_hemi PRIVATE -Wall -Wextra)
