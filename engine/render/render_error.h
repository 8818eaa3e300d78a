#pragma once

//! \file The render engine's error type, in the family of engine/geometry/core/exceptions.h.

#include "engine/geometry/core/exceptions.h"

namespace lapedit {

//! No GL context could be made, a shader did not compile, a framebuffer is incomplete, or the
//! context lacks OpenGL 3.3 core. The message names the function and the GL/EGL reason.
class RenderException : public Exception {
public:
    using Exception::Exception;
};

}  // namespace lapedit
