# ui/: Dear ImGui panels and interaction tools. They read an EditorView (the editor's state
# plus what the window knows) and emit UiActions (Commands, previews, file requests); they
# never call a solver or GL directly. The app executes the actions.
file(GLOB LAPEDIT_UI_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/panels/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/tools/*.cpp)
add_library(lapedit_ui STATIC ${LAPEDIT_UI_SOURCES})
add_library(lapedit::ui ALIAS lapedit_ui)
target_include_directories(lapedit_ui PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(lapedit_ui PUBLIC lapedit::edit lapedit::scene lapedit::imgui)
target_compile_options(lapedit_ui PRIVATE ${LAPEDIT_WARNINGS})
