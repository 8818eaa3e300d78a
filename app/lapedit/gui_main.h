#pragma once

//! \file The editor's window: GLFW + Dear ImGui's OpenGL3 backend around an EditorApp (the main
//! loop of ImGui's example_glfw_opengl3).

#include "app/lapedit/editor_app.h"

namespace lapedit {

//! Opens the window and runs until it is closed. Returns the process exit code; errors
//! (no display, no OpenGL 3.3, a mesh that cannot be opened) are printed, not thrown.
int run_editor_window(AppOptions options);

}  // namespace lapedit
