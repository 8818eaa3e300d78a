# libFuzzer targets, built by tests/fuzz/run.sh in build-fuzz/ with clang and -DLAPEDIT_FUZZ=ON
# (the whole engine then carries coverage and ASan + UBSan). See docs/robustness.md.
# In the gcc ASan tree (tests/sanitize.sh) the same targets are built with regress_main.cpp
# instead of libFuzzer, on the tree's engine libraries: `tests/fuzz/run.sh --regress` then
# replays the seeds there (FUZZ_BUILD_DIR=build-asan), which is what ./test.sh runs.
if(NOT LAPEDIT_FUZZ)
  add_library(lapedit_fuzz_regress_main OBJECT regress_main.cpp)
  set(formats off obj ply stl)
  foreach(index RANGE 3)
    list(GET formats ${index} format)
    add_executable(fuzz_${format} fuzz_mesh_readers.cpp)
    target_compile_definitions(fuzz_${format} PRIVATE LAPEDIT_FUZZ_FORMAT=${index})
    target_link_libraries(fuzz_${format} PRIVATE lapedit::geometry)
  endforeach()
  add_executable(fuzz_session fuzz_session.cpp)
  target_link_libraries(fuzz_session PRIVATE lapedit::edit)
  add_executable(fuzz_lap_options fuzz_lap_options.cpp)
  target_link_libraries(fuzz_lap_options PRIVATE lapedit_cli)
  foreach(target fuzz_off fuzz_obj fuzz_ply fuzz_stl fuzz_session fuzz_lap_options)
    target_link_libraries(${target} PRIVATE lapedit_fuzz_regress_main)
    set_target_properties(${target} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/fuzz)
  endforeach()
  return()
endif()

# The reader targets link only the mesh IO sources, so they build (and start) first.
add_library(lapedit_fuzz_io STATIC
  ${PROJECT_SOURCE_DIR}/engine/geometry/mesh/mesh.cpp
  ${PROJECT_SOURCE_DIR}/engine/geometry/io/io.cpp
  ${PROJECT_SOURCE_DIR}/engine/geometry/io/io_detail.cpp
  ${PROJECT_SOURCE_DIR}/engine/geometry/io/io_file.cpp
  ${PROJECT_SOURCE_DIR}/engine/geometry/io/io_off.cpp
  ${PROJECT_SOURCE_DIR}/engine/geometry/io/io_obj.cpp
  ${PROJECT_SOURCE_DIR}/engine/geometry/io/io_ply.cpp
  ${PROJECT_SOURCE_DIR}/engine/geometry/io/io_stl.cpp
  ${PROJECT_SOURCE_DIR}/engine/geometry/io/io_write.cpp)
target_include_directories(lapedit_fuzz_io PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(lapedit_fuzz_io PUBLIC Eigen3::Eigen
                                      PRIVATE tinyobjloader::tinyobjloader_double)
set(formats off obj ply stl)
foreach(index RANGE 3)
  list(GET formats ${index} format)
  add_executable(fuzz_${format} fuzz_mesh_readers.cpp)
  target_compile_definitions(fuzz_${format} PRIVATE LAPEDIT_FUZZ_FORMAT=${index})
  target_link_libraries(fuzz_${format} PRIVATE lapedit_fuzz_io)
endforeach()
add_executable(fuzz_session fuzz_session.cpp)
target_link_libraries(fuzz_session PRIVATE lapedit::edit)
add_executable(fuzz_lap_options fuzz_lap_options.cpp ${PROJECT_SOURCE_DIR}/app/lap/lap_options.cpp)
target_include_directories(fuzz_lap_options PRIVATE ${PROJECT_SOURCE_DIR})
# lap_options reads the method table and the parameterization options (engine/edit, Eigen).
target_link_libraries(fuzz_lap_options PRIVATE lapedit::edit)
foreach(target fuzz_off fuzz_obj fuzz_ply fuzz_stl fuzz_session fuzz_lap_options)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  set_target_properties(${target} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/fuzz)
endforeach()
