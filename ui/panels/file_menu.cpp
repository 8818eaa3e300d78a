#include "ui/panels/file_menu.h"

#include <filesystem>
#include <utility>

namespace lapedit::ui {

bool request_open(const std::string& path, UiActions& out) {
    if (is_session_path(path)) {
        out.open_session = path;
        return true;
    }
    if (has_extension(path, purpose_extensions(FileBrowserState::Purpose::OpenMesh))) {
        out.open_mesh = path;
        return true;
    }
    return false;
}

bool open_dropped_files(const std::vector<std::string>& paths, UiActions& out,
                        std::string& status) {
    for (const std::string& path : paths) {
        if (request_open(path, out))
            return true;
    }
    if (!paths.empty()) {
        status = "cannot open '" + std::filesystem::path(paths.front()).filename().string() +
                 "': drop a mesh (.off .obj .ply .stl) or a session (.json)";
    }
    return false;
}

void ask_for_file(const EditorView& view, UiState& ui, FileBrowserState::Purpose purpose) {
    using P = FileBrowserState::Purpose;
    std::string name;
    if (purpose == P::SaveSession && !view.session_path.empty()) {
        name = std::filesystem::path(view.session_path).filename().string();
    } else if (is_save_purpose(purpose)) {
        name = default_save_name(purpose, view.mesh_path,
                                 absolute_directory(ui.file_browser.directory));
    }
    open_file_browser(ui.file_browser, purpose, name);
}

void save_session_or_ask(const EditorView& view, UiState& ui, UiActions& out) {
    if (!view.session_path.empty()) {
        out.save_session = view.session_path;
    } else {
        ask_for_file(view, ui, FileBrowserState::Purpose::SaveSession);
    }
}

void request_quit(const EditorView& view, UiState& ui, UiActions& out) {
    if (view.unsaved) {
        ui.file_browser.quit_requested = true;
    } else {
        out.quit = true;
    }
}

bool dialog_open(const EditorView& view, const UiState& ui) {
    const FileBrowserState& b = ui.file_browser;
    return b.purpose != FileBrowserState::Purpose::None || b.open_requested || b.quit_requested ||
           b.replace_requested.pending() || !view.recovery_offer.empty();
}

void answer_quit(QuitAnswer answer, const EditorView& view, UiState& ui, UiActions& out) {
    ui.file_browser.quit_requested = false;
    switch (answer) {
        case QuitAnswer::Save:
            if (!view.session_path.empty()) {
                // The app saves first and stays when the save fails (the status says why).
                out.save_session = view.session_path;
                out.quit = true;
            } else {
                ask_for_file(view, ui, FileBrowserState::Purpose::SaveSession);
                ui.file_browser.quit_after_save = true;
            }
            break;
        case QuitAnswer::Discard:
            out.quit = true;
            out.discard_edits = true;
            break;
        case QuitAnswer::Cancel:
            break;
    }
}

bool ask_before_replacing(const EditorView& view, UiState& ui, UiActions& out) {
    using P = FileBrowserState::Purpose;
    if (!out.open_mesh && !out.open_session)
        return false;
    if (!view.unsaved || out.discard_edits || out.save_session)
        return false;
    // A later request replaces one still waiting: the question names the file it is about.
    FileBrowserState::PendingOpen& pending = ui.file_browser.replace_requested;
    pending.purpose = out.open_session ? P::OpenSession : P::OpenMesh;
    pending.path = out.open_session ? *out.open_session : *out.open_mesh;
    out.open_mesh.reset();
    out.open_session.reset();
    return true;
}

void answer_replace(UnsavedAnswer answer, const EditorView& view, UiState& ui, UiActions& out) {
    const FileBrowserState::PendingOpen pending =
        std::exchange(ui.file_browser.replace_requested, {});
    if (!pending.pending())
        return;
    switch (answer) {
        case UnsavedAnswer::Save:
            if (!view.session_path.empty()) {
                // The app saves first and opens only when the save succeeded.
                out.save_session = view.session_path;
                apply_browser_choice(pending.purpose, pending.path, out);
            } else {
                ask_for_file(view, ui, FileBrowserState::Purpose::SaveSession);
                ui.file_browser.open_after_save = pending;
            }
            break;
        case UnsavedAnswer::Discard:
            apply_browser_choice(pending.purpose, pending.path, out);
            out.discard_edits = true;
            break;
        case UnsavedAnswer::Cancel:
            break;
    }
}

void apply_browser_choice(FileBrowserState::Purpose purpose, const std::string& path,
                          UiActions& out) {
    using P = FileBrowserState::Purpose;
    switch (purpose) {
        case P::OpenMesh:
            out.open_mesh = path;
            break;
        case P::SaveMesh:
            out.save_mesh = path;
            break;
        case P::OpenSession:
            out.open_session = path;
            break;
        case P::SaveSession:
            out.save_session = path;
            break;
        case P::Screenshot:
            out.screenshot = path;
            break;
        case P::None:
            break;
    }
}

Command toggle_view_command(const ViewSettings& current, ViewToggle which) {
    SetViewCommand c;
    switch (which) {
        case ViewToggle::Wireframe:
            c.wireframe = !current.wireframe;
            break;
        case ViewToggle::FlatShading:
            c.shading = Named<bool>(!current.flat);  // true: "flat"
            break;
        case ViewToggle::UvView:
            c.mode = Named<bool>(!current.uv_view);  // true: "uv"
            break;
        case ViewToggle::Checker:
            c.checker = !current.checker;
            break;
    }
    return c;
}

const char* preset_name(ViewPreset preset) {
    switch (preset) {
        case ViewPreset::Front:
            return "Front";
        case ViewPreset::Back:
            return "Back";
        case ViewPreset::Left:
            return "Left";
        case ViewPreset::Right:
            return "Right";
        case ViewPreset::Top:
            return "Top";
        case ViewPreset::Bottom:
            return "Bottom";
    }
    return "?";
}

}  // namespace lapedit::ui
