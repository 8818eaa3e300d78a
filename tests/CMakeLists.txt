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

# One test program: its sources, the libraries every unit test links, its ctest registration.
function(lapedit_unit_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE lapedit::geometry lapedit::edit lapedit_cli
                        lapedit_test_support lapedit_test_lap_runner GTest::gtest_main)
  # The bench's editor-path rows, which lapedit compiles in from the same library.
  foreach(src ${ARGN})
    if(src MATCHES "/test_bench_editor_path\\.cpp$")
      target_link_libraries(${name} PRIVATE lapedit_bench_core)
    endif()
  endforeach()
  if(TARGET lapedit_ui)
    foreach(src ${ARGN})
      if(src MATCHES "/(test_ui_[^/]*|test_polygon_tools\\.cpp)$")
        target_link_libraries(${name} PRIVATE lapedit::ui)
        break()
      endif()
    endforeach()
  endif()
  lapedit_test_paths(${name})
  add_dependencies(${name} lap lapedit)
  set(labels)
  foreach(src ${ARGN})
    # All 143 libcgal-demo meshes through four solvers: ~30 s here, several minutes under ASan,
    # where the same readers and solvers already run in the other tests and the fuzzers. The
    # session budget measures peak memory, which ASan's shadow memory multiplies.
    if(src MATCHES "/(test_cgal_meshes|test_session_budget)\\.cpp$")
      set(labels LABELS asan_skip)
    endif()
  endforeach()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 ${labels})
  set_property(GLOBAL APPEND PROPERTY LAPEDIT_UNIT_TEST_PROGRAMS ${name})
endfunction()

# The tests of an area, one program each in the ASan tree (LAPEDIT_UNITY_TESTS); a test file
# named in no group joins test_group_other. A group holds no test_cgal_meshes or
# test_session_budget (label asan_skip) beside others: a label applies to a program's tests.
set(LAPEDIT_TEST_GROUP_mesh test_mesh test_io test_io_hostile test_polygon_io test_normals
    test_subdivision test_mollification test_layering test_unity_names)
set(LAPEDIT_TEST_GROUP_operators test_laplacian test_polygon_laplacian test_curvature
    test_spectral test_interpolation test_factorization test_texture test_parameterization)
set(LAPEDIT_TEST_GROUP_deform test_arap test_arap_rotation test_bilaplacian test_membrane
    test_handle_basis test_roi_editing test_anchor_change test_polygon_methods)
set(LAPEDIT_TEST_GROUP_methods test_editing test_groups test_invariance test_deform_options
    test_method_registry test_budgets test_copies)
set(LAPEDIT_TEST_GROUP_edit test_editor test_history test_session test_recovery
    test_solve_service test_drag_paths test_edit_status test_typed_commands test_sha256)
set(LAPEDIT_TEST_GROUP_cli test_lap_cli test_lap_editor test_lap_image test_lap_outputs
    test_polygon_lap test_replay test_replay_ownership test_robustness test_bench_cli)
set(LAPEDIT_TEST_GROUP_ui test_ui_file test_ui_info test_ui_input test_ui_keys test_ui_layout
    test_ui_panels test_ui_status test_ui_tools)
set(LAPEDIT_TEST_GROUP_polygon test_polygon_drag test_polygon_param test_polygon_round_trip
    test_polygon_tools)
set(LAPEDIT_TEST_GROUP_asan_skip test_cgal_meshes test_session_budget)
set(LAPEDIT_TEST_GROUPS mesh operators deform methods edit cli ui polygon asan_skip)

# Unity sources for the test programs: an area's test files (up to nine) in one program and one
# translation unit, so GoogleTest, Eigen and the engine's headers are parsed and their common
# templates instantiated and instrumented once per area, and an area is one link and one test
# discovery. ./test.sh and ./run.sh configure build/ with it (third_party/bootstrap.sh), and
# tests/sanitize.sh the ASan tree; configure with -DLAPEDIT_UNITY_TESTS=OFF for one program per
# file, which rebuilds and runs on its own. File-scope names must be unique among the test files
# (tests/unit/test_unity_names.cpp checks it in every tree).
option(LAPEDIT_UNITY_TESTS "Group the test programs by area and compile them as unity sources" OFF)

file(GLOB LAPEDIT_UNIT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/test_*.cpp)
if(LAPEDIT_UNITY_TESTS)
  set(grouped)
  foreach(group ${LAPEDIT_TEST_GROUPS})
    set(sources)
    foreach(name ${LAPEDIT_TEST_GROUP_${group}})
      list(APPEND sources ${CMAKE_CURRENT_SOURCE_DIR}/unit/${name}.cpp)
      list(APPEND grouped ${name})
    endforeach()
    # The ASan tree runs no asan_skip test (tests/sanitize.sh), so it does not build them.
    if(group STREQUAL "asan_skip" AND LAPEDIT_SANITIZE MATCHES "address")
      continue()
    endif()
    lapedit_unit_test(test_group_${group} ${sources})
    set_target_properties(test_group_${group} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 0)
  endforeach()
  set(others)
  foreach(src ${LAPEDIT_UNIT_TESTS})
    get_filename_component(name ${src} NAME_WE)
    if(NOT name IN_LIST grouped)
      list(APPEND others ${src})
    endif()
  endforeach()
  if(others)
    lapedit_unit_test(test_group_other ${others})
    set_target_properties(test_group_other PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 0)
  endif()
else()
  # One program per tests/unit/test_<area>.cpp, so an area builds and runs on its own.
  foreach(src ${LAPEDIT_UNIT_TESTS})
    get_filename_component(name ${src} NAME_WE)
    lapedit_unit_test(${name} ${src})
  endforeach()
endif()
# The unit test programs of this tree, one a line, and a target that builds them all
# (tests/sanitize.sh asan-quick runs them).
get_property(LAPEDIT_UNIT_TEST_PROGRAMS GLOBAL PROPERTY LAPEDIT_UNIT_TEST_PROGRAMS)
string(REPLACE ";" "\n" programs "${LAPEDIT_UNIT_TEST_PROGRAMS}")
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/unit_test_programs.txt "${programs}\n")
add_custom_target(lapedit_unit_tests DEPENDS ${LAPEDIT_UNIT_TEST_PROGRAMS})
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
