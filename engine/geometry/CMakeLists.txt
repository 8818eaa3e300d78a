# engine/geometry: pure C++ and Eigen (plus CHOLMOD, Spectra, tinyobjloader and stb behind .cpp
# files). No GL, GLFW, ImGui or GLM here: tests/unit/test_layering.cpp checks it.
file(GLOB_RECURSE LAPEDIT_GEOMETRY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(lapedit_geometry STATIC ${LAPEDIT_GEOMETRY_SOURCES})
add_library(lapedit::geometry ALIAS lapedit_geometry)
target_include_directories(lapedit_geometry PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(lapedit_geometry
  PUBLIC Eigen3::Eigen Threads::Threads ${CMAKE_DL_LIBS}
  PRIVATE lapedit::cholmod lapedit::spectra lapedit::stb tinyobjloader::tinyobjloader_double)
target_compile_options(lapedit_geometry PRIVATE ${LAPEDIT_WARNINGS})
set_target_properties(lapedit_geometry PROPERTIES POSITION_INDEPENDENT_CODE ON)
