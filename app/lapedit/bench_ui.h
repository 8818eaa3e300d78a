#pragma once

//! \file `lapedit bench`'s UI-frame figure: the editor's frame loop, headless (EGL), timed
//! while idle and while the SolveService prepares a structure of the same mesh.

#include <string>
#include <vector>

#include "engine/geometry/mesh/mesh.h"

namespace lapedit {

struct UiFrameFigures {
    double idle_ms = 0, preparing_ms = 0;  //!< median frame() of each loop
    int idle_frames = 0, preparing_frames = 0;
    double prepare_s = 0;  //!< how long the preparation ran
    std::string skipped;   //!< why it was not measured ("" when it was)
};

//! Opens `mesh` in a headless EditorApp (1280 by 800), times `idle_frames` frames with nothing
//! running, then constrains the anchors (`fixed` and `handles`, least squares, as one handle
//! group: one structure) and times every frame while the SolveService prepares it. Without a GL
//! context (or a build without the editor) the figures say why in `skipped`.
UiFrameFigures ui_frame_figures(const Mesh& mesh, const std::vector<int>& fixed,
                                const std::vector<int>& handles, int idle_frames);

}  // namespace lapedit
