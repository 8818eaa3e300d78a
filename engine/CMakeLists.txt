add_subdirectory(geometry)
# render: its GL-free targets (picking, camera, images) always, the GL renderer with the GUI.
add_subdirectory(render)
if(LAPEDIT_BUILD_GUI)
  # engine/render and engine/edit arrive with the editor (see docs/architecture.md).
endif()
