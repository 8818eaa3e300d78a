add_subdirectory(geometry)
# render: its GL-free targets (picking, camera, images) always, the GL renderer with the GUI.
add_subdirectory(render)
add_subdirectory(edit)
if(LAPEDIT_BUILD_GUI)
  add_subdirectory(scene)
endif()
