#pragma once

//! \file Internal: the OpenGL 3.3+ core API. Debian's glvnd libOpenGL exports every core entry
//! point, so no loader is needed: prototypes come from glcorearb.h. Include only from .cpp files
//! of engine/render (public headers stay free of GL).

#ifndef GL_GLEXT_PROTOTYPES
#define GL_GLEXT_PROTOTYPES 1
#endif
#include <GL/glcorearb.h>
