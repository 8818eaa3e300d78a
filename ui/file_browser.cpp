#include "ui/file_browser.h"

#include <imgui.h>

namespace lapedit::ui {

void open_file_browser(FileBrowserState& state, FileBrowserState::Purpose purpose) {
    state.purpose = purpose;
    state.open_requested = true;
}

bool file_browser(FileBrowserState&, std::string&) {
    return false;
}

}  // namespace lapedit::ui
