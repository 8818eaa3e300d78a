# engine/edit: the editor model (Document, Commands, the Editor, sessions) and the SolveService
# thread. GL-free: it depends on engine/geometry and the GL-free render_core (colormaps) only, so
# it is tested without a display.
file(GLOB LAPEDIT_EDIT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/persistence/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/jobs/*.cpp)
add_library(lapedit_edit STATIC ${LAPEDIT_EDIT_SOURCES})
add_library(lapedit::edit ALIAS lapedit_edit)
target_include_directories(lapedit_edit PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(lapedit_edit PUBLIC lapedit::geometry lapedit::render_core nlohmann_json::nlohmann_json)
target_compile_options(lapedit_edit PRIVATE ${LAPEDIT_WARNINGS})
