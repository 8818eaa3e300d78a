#include "app/lapedit/bench_ui.h"

namespace lapedit {

UiFrameFigures ui_frame_figures(const Mesh&, const std::vector<int>&, const std::vector<int>&,
                                int) {
    UiFrameFigures f;
    f.skipped = "built without the editor window";
    return f;
}

}  // namespace lapedit
