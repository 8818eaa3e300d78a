add_subdirectory(geometry)
if(LAPEDIT_BUILD_GUI)
  # engine/render and engine/edit arrive with the editor (see docs/architecture.md).
endif()
