cmake_minimum_required(VERSION 3.18)
project(whitted_tracer LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)

find_package(Python 3.11 COMPONENTS Interpreter Development.Module REQUIRED)
execute_process(
  COMMAND "${Python_EXECUTABLE}" -m nanobind --cmake_dir
  OUTPUT_STRIP_TRAILING_WHITESPACE OUTPUT_VARIABLE nanobind_ROOT)
find_package(nanobind CONFIG REQUIRED)

# The core is plain C++: a static library that a C++ test could link alone.
add_library(tracer_core STATIC
  tracer/src/bvh.cpp
  tracer/src/bvh_tree.cpp
  tracer/src/direction_grid.cpp
  tracer/src/mirror_grid.cpp
  tracer/src/scene.cpp
  tracer/src/integrator.cpp
  tracer/src/queries.cpp
  tracer/src/render.cpp
  tracer/src/shape.cpp
  tracer/src/trace_path.cpp)
# Hidden symbols: the core is linked into one module, so its calls need no PLT and
# the compiler may inline them (default visibility makes every function interposable).
set_target_properties(tracer_core PROPERTIES POSITION_INDEPENDENT_CODE ON
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
find_package(Threads REQUIRED)
target_link_libraries(tracer_core PUBLIC Threads::Threads)
# No -ffast-math: IEEE semantics keep NaN checks and the stable root forms meaningful.
# -fno-math-errno changes no result: std::sqrt becomes one instruction instead of
# one plus a library call that would set errno for a negative argument (about 3%
# of the instructions of a diffuse bench scene, measured with callgrind). Public:
# the module that links the core compiles it again in its link-time optimisation.
target_compile_options(tracer_core PRIVATE -Wall -Wextra)
# -ffp-contract=off: GCC contracts a * b + c into one FMA in C++ whatever the
# standard mode, wherever the target has FMA (-march=native, x86-64-v3); that
# changes roundings, and the digests of the tutorial-mode and two adaptive mesh
# renders changed with -march=x86-64-v3 until this was given. The baseline target
# has no FMA, so this changes nothing there.
target_compile_options(tracer_core PUBLIC -fno-math-errno -ffp-contract=off)

option(TRACER_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
if(TRACER_SANITIZE)
  target_compile_options(tracer_core PUBLIC -fsanitize=address,undefined -fno-sanitize-recover=all
                         -fno-omit-frame-pointer)
  target_link_options(tracer_core PUBLIC -fsanitize=address,undefined)
endif()

# The core's C++ tests, one file per concept (tests/cpp/test_*.cpp), in one driver
# run plain, under the sanitizers and under valgrind (make sanitize).
option(TRACER_BUILD_TESTS "Build the C++ tests of the core" OFF)
if(TRACER_BUILD_TESTS)
  file(GLOB tracer_cpp_tests CONFIGURE_DEPENDS tests/cpp/test_*.cpp)
  add_executable(core_tests tests/cpp/check_main.cpp ${tracer_cpp_tests})
  target_include_directories(core_tests PRIVATE tracer/src tests/cpp)
  target_link_libraries(core_tests PRIVATE tracer_core)
endif()

nanobind_add_module(_core NB_STATIC tracer/src/bindings.cpp)
target_link_libraries(_core PRIVATE tracer_core)

# Link-time optimisation lets the integrator inline the scene's intersection
# routines across files (about 3% fewer instructions per sample); off where the
# toolchain lacks it. It changes no arithmetic: there is no -ffast-math and no
# contraction into FMA (-ffp-contract=off above), so images stay bit-identical.
# TRACER_IPO=OFF: the mutation test's builds (harness/mutation) rebuild one file in
# seconds instead of relinking the whole core with LTO; the digests stay the same.
option(TRACER_IPO "Link-time optimisation where the toolchain has it" ON)
include(CheckIPOSupported)
check_ipo_supported(RESULT tracer_ipo OUTPUT tracer_ipo_why LANGUAGES CXX)
if(tracer_ipo AND TRACER_IPO AND NOT TRACER_SANITIZE)
  set_property(TARGET tracer_core _core PROPERTY INTERPROCEDURAL_OPTIMIZATION ON)
endif()
install(TARGETS _core LIBRARY DESTINATION tracer)

# Package data of the wheel (harness/suite.py, harness/build_info.py). The suite,
# scenes/ with its meshes and bench scenes, installed from the checkout's one copy,
# so an installed `tracer conform` and `tracer bench` need no repository.
install(DIRECTORY scenes/ DESTINATION harness/suite)
# The version and commit the wheel is built from, recorded now: an installed package
# never asks git where it lies. The commit only when the source folder is a git
# checkout's top level itself (an sdist unpacked inside another repository is not).
set(tracer_commit "null")
find_package(Git QUIET)
if(GIT_FOUND)
  execute_process(
    COMMAND "${GIT_EXECUTABLE}" -C "${CMAKE_SOURCE_DIR}" rev-parse --show-toplevel
    OUTPUT_VARIABLE tracer_git_top OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  get_filename_component(tracer_git_top "${tracer_git_top}" REALPATH)
  get_filename_component(tracer_source "${CMAKE_SOURCE_DIR}" REALPATH)
  if(tracer_git_top STREQUAL tracer_source)
    execute_process(
      COMMAND "${GIT_EXECUTABLE}" -C "${CMAKE_SOURCE_DIR}" rev-parse --short HEAD
      OUTPUT_VARIABLE tracer_git_head OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
    if(tracer_git_head)
      set(tracer_commit "\"${tracer_git_head}\"")
    endif()
  endif()
endif()
file(WRITE "${CMAKE_BINARY_DIR}/_build.json"
  "{\"version\": \"${SKBUILD_PROJECT_VERSION}\", \"commit\": ${tracer_commit}}\n")
install(FILES "${CMAKE_BINARY_DIR}/_build.json" DESTINATION harness)
