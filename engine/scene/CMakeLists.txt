# engine/scene: what a Document looks like through the render engine (view state, camera,
# layer uploads). Shared by the editor window and `lapedit replay`, so both draw the same image.
add_library(lapedit_scene STATIC document_scene.cpp)
add_library(lapedit::scene ALIAS lapedit_scene)
target_link_libraries(lapedit_scene PUBLIC lapedit::edit lapedit::render)
target_compile_options(lapedit_scene PRIVATE ${LAPEDIT_WARNINGS})
