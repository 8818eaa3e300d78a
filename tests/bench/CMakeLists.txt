# Benchmarks print figures; they never gate a test. Run: build/tests/bench/bench_<name>.
find_package(benchmark REQUIRED)
file(GLOB LAPEDIT_BENCHES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(src ${LAPEDIT_BENCHES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE lapedit::geometry benchmark::benchmark)
  target_compile_definitions(${name} PRIVATE LAPEDIT_CGAL_MESHES="${LAPEDIT_CGAL_MESHES}")
endforeach()
