find_package(GTest REQUIRED)
include(GoogleTest)

# In an ASan + UBSan tree, UBSan's checks of the test programs' own sources (their code and the
# templates and inline functions instantiated there) cost a large share of their compile time. OFF
# leaves them to the engine, ui and app sources (tests/sanitize.sh, docs/testing.md).
option(LAPEDIT_TEST_UBSAN "UBSan also in the test programs' sources of a sanitizer tree" ON)
if(LAPEDIT_SANITIZE MATCHES "undefined" AND NOT LAPEDIT_TEST_UBSAN)
  add_compile_options(-fno-sanitize=undefined)
endif()

# Real meshes from Debian's libcgal-demo, unpacked by tests/fetch_cgal_meshes.sh (./test.sh runs
# it). Tests that need them fail, not skip, when they are missing.
set(LAPEDIT_CGAL_MESHES ${PROJECT_BINARY_DIR}/cgal-data/data/meshes)

# What tests/unit/support.h needs of every test executable: the include root and the paths
# of the sources, the CGAL meshes, a scratch folder (in the caller's build folder) and bin/.
function(lapedit_test_paths target)
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(${target} PRIVATE
    LAPEDIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    LAPEDIT_CGAL_MESHES="${LAPEDIT_CGAL_MESHES}"
    LAPEDIT_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/tmp"
    LAPEDIT_BIN_DIR="${PROJECT_BINARY_DIR}/bin")
endfunction()

# The helpers every test executable shares (tests/unit/support.h, lap_runner.h), compiled once
# rather than once per executable: with ~45 test programs and three build trees (Release, ASan,
# TSan) that was ~270 compiles of the same two files on a cold CI machine.
add_library(lapedit_test_support STATIC unit/support.cpp)
target_link_libraries(lapedit_test_support PUBLIC lapedit::geometry GTest::gtest)
lapedit_test_paths(lapedit_test_support)
add_library(lapedit_test_lap_runner STATIC unit/lap_runner.cpp)
target_link_libraries(lapedit_test_lap_runner PUBLIC lapedit_cli)
target_include_directories(lapedit_test_lap_runner PRIVATE ${PROJECT_SOURCE_DIR})

# One executable per tests/unit/test_<area>.cpp, so an area builds and runs on its own.
file(GLOB LAPEDIT_UNIT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/test_*.cpp)
foreach(src ${LAPEDIT_UNIT_TESTS})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE lapedit::geometry lapedit::edit lapedit_cli
                        lapedit_test_support lapedit_test_lap_runner GTest::gtest_main)
  if((name MATCHES "^test_ui_" OR name STREQUAL "test_polygon_tools") AND TARGET lapedit_ui)
    target_link_libraries(${name} PRIVATE lapedit::ui)
  endif()
  lapedit_test_paths(${name})
  add_dependencies(${name} lap lapedit)
  if(name STREQUAL "test_cgal_meshes" OR name STREQUAL "test_session_budget")
    # All 143 libcgal-demo meshes through four solvers: ~30 s here, several minutes under ASan,
    # where the same readers and solvers already run in the other tests and the fuzzers. The
    # session budget measures peak memory, which ASan's shadow memory multiplies.
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 LABELS asan_skip)
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
  endif()
endforeach()
# The bench's editor-path rows are part of the lapedit executable; their test compiles them in.
target_sources(test_bench_editor_path PRIVATE
               ${PROJECT_SOURCE_DIR}/app/lapedit/bench_editor_path.cpp
               ${PROJECT_SOURCE_DIR}/app/lapedit/bench_controls.cpp
               ${PROJECT_SOURCE_DIR}/app/lapedit/bench_figures.cpp
               ${PROJECT_SOURCE_DIR}/app/lapedit/bench_targets.cpp
               ${PROJECT_SOURCE_DIR}/app/lapedit/replay_report.cpp)
target_include_directories(test_bench_editor_path PRIVATE ${PROJECT_SOURCE_DIR})
add_subdirectory(tsan)

if(LAPEDIT_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

# Render engine tests: GL-free camera/picking/image tests and headless EGL golden renders.
if(LAPEDIT_BUILD_GUI)
  add_subdirectory(render)
  add_subdirectory(sessions)
endif()
if(TARGET lapedit_app)
  add_subdirectory(app)
  add_subdirectory(gui)
endif()
if(TARGET bench_picking)
  target_link_libraries(bench_picking PRIVATE lapedit::picking)
endif()
