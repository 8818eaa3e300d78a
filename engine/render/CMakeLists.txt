# engine/render: the render engine. The GL-free parts are targets of their own, so their tests
# and benchmarks link no GL: lapedit::picking (BVH ray picking) and lapedit::render_core
# (camera, colormaps, bitmap font, images and image diff, normals). lapedit::render adds the
# OpenGL 3.3 core renderer and its two context backends (GLFW window, headless EGL).

add_library(lapedit_picking STATIC picking.cpp)
add_library(lapedit::picking ALIAS lapedit_picking)
target_link_libraries(lapedit_picking PUBLIC lapedit::geometry)

add_library(lapedit_render_core STATIC
  camera.cpp colormap.cpp font.cpp image.cpp image_diff.cpp normals.cpp)
add_library(lapedit::render_core ALIAS lapedit_render_core)
target_link_libraries(lapedit_render_core PUBLIC lapedit::geometry PRIVATE lapedit::stb)

set(LAPEDIT_RENDER_TARGETS lapedit_picking lapedit_render_core)

if(LAPEDIT_BUILD_GUI)
  # Imported targets are directory-scoped: find them here too (third_party/ did the checks).
  find_package(OpenGL REQUIRED COMPONENTS OpenGL EGL)
  find_package(glfw3 3.3 REQUIRED)
  add_library(lapedit_render STATIC
    context.cpp context_egl.cpp context_glfw.cpp shaders.cpp mesh_buffers.cpp render_target.cpp
    renderer.cpp)
  add_library(lapedit::render ALIAS lapedit_render)
  target_link_libraries(lapedit_render
    PUBLIC lapedit::render_core lapedit::picking
    PRIVATE OpenGL::OpenGL OpenGL::EGL glfw)
  list(APPEND LAPEDIT_RENDER_TARGETS lapedit_render)
endif()

foreach(target ${LAPEDIT_RENDER_TARGETS})
  target_compile_options(${target} PRIVATE ${LAPEDIT_WARNINGS})
  set_target_properties(${target} PROPERTIES POSITION_INDEPENDENT_CODE ON)
endforeach()
