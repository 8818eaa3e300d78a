cmake_minimum_required(VERSION 3.22)
project(lapedit VERSION 0.1.0 LANGUAGES C CXX)

# lapedit: an interactive Laplacian mesh editor. See README.md and docs/architecture.md.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(LAPEDIT_BUILD_TESTS "Build the tests" ON)
option(LAPEDIT_BUILD_BENCHMARKS "Build the benchmarks" ON)
option(LAPEDIT_BUILD_GUI "Build the render engine, the editor UI and GLFW/EGL code" ON)
option(LAPEDIT_TSAN "Build with ThreadSanitizer" OFF)
option(LAPEDIT_BENCH_CGAL "Compile CGAL's ARAP into `lapedit bench` as its reference" ON)

# ccache unless the command line names another launcher.
find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
  set(CMAKE_C_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

# The sanitizer and fuzz trees need line tables for their reports: the build type's debug level
# where it has one (tests/sanitize.sh and tests/fuzz/run.sh use RelWithDebInfo at -g1, which a
# later plain -g would raise to full debug information, costly to compile), -g1 otherwise.
set(LAPEDIT_REPORT_DEBUG_INFO $<$<NOT:$<CONFIG:Debug,RelWithDebInfo>>:-g1>)

if(LAPEDIT_TSAN)
  add_compile_options(-fsanitize=thread ${LAPEDIT_REPORT_DEBUG_INFO})
  add_link_options(-fsanitize=thread)
endif()

# Sanitizer builds (tests/sanitize.sh): e.g. -DLAPEDIT_SANITIZE=address,undefined. UBSan
# reports are made fatal, so a test with undefined behaviour fails.
set(LAPEDIT_SANITIZE "" CACHE STRING "Build with these -fsanitize= checks (e.g. address,undefined)")
if(LAPEDIT_SANITIZE)
  add_compile_options(-fsanitize=${LAPEDIT_SANITIZE} -fno-omit-frame-pointer
                      ${LAPEDIT_REPORT_DEBUG_INFO} -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=${LAPEDIT_SANITIZE})
endif()

# libFuzzer targets (tests/fuzz/run.sh, clang only): the engine built with coverage and
# ASan + UBSan; only the fuzz targets are meant to be built in such a tree.
option(LAPEDIT_FUZZ "Build the libFuzzer targets of tests/fuzz (clang)" OFF)
if(LAPEDIT_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      ${LAPEDIT_REPORT_DEBUG_INFO} -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# Warnings for our own targets only (system headers are -isystem).
set(LAPEDIT_WARNINGS -Wall -Wextra -Wpedantic -Wno-unused-parameter)

# Everything comes from Debian packages; third_party/ holds the glue.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)
find_package(tinyobjloader REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
add_subdirectory(third_party)

# Unity builds of the engine, ui and app targets (tests/sanitize.sh turns them on in the
# sanitizer trees): a few .cpp files of one target compiled as one translation unit share the
# parsing and instantiation of their common headers. File-scope names must then be unique per
# folder; tests/unit/test_unity_names.cpp checks it in every tree.
option(LAPEDIT_UNITY_BUILD "Compile the engine/, ui/ and app/ targets as unity sources" OFF)
set(CMAKE_UNITY_BUILD ${LAPEDIT_UNITY_BUILD})
add_subdirectory(engine)
if(LAPEDIT_BUILD_GUI)
  add_subdirectory(ui)
endif()
add_subdirectory(app)
set(CMAKE_UNITY_BUILD OFF)

if(LAPEDIT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
# The fuzz targets: with libFuzzer in the clang fuzz tree, as regression drivers in the ASan tree.
if(LAPEDIT_FUZZ OR (LAPEDIT_SANITIZE MATCHES "address" AND LAPEDIT_BUILD_TESTS))
  add_subdirectory(tests/fuzz)
endif()
