add_subdirectory(geometry)
add_subdirectory(edit)
if(LAPEDIT_BUILD_GUI)
  # engine/render arrives with the editor (see docs/architecture.md).
endif()
