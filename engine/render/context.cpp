#include "engine/render/context.h"

#include "engine/render/gl.h"

namespace lapedit {

std::string RenderContext::description() const {
    const auto* version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
    const auto* renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
    return std::string(version ? version : "?") + " / " + (renderer ? renderer : "?");
}

}  // namespace lapedit
