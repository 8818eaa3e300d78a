# libFuzzer targets, built by tests/fuzz/run.sh in build-fuzz/ with clang and -DLAPEDIT_FUZZ=ON
# (the whole engine then carries coverage and ASan + UBSan). See docs/robustness.md.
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
