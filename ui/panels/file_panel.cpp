#include <filesystem>
#include <optional>
#include <string>

#include <imgui.h>

#include "ui/panels/file_menu.h"
#include "ui/panels/panels.h"
#include "ui/tools/viewport_tools.h"

namespace lapedit::ui {

namespace {

using Purpose = FileBrowserState::Purpose;

// Esc closes the open menu (ImGui 1.86 does it only with keyboard navigation on). Called inside
// a menu: closing a menu closes its parent menus too, so Esc in "Recent files" closes them all.
void close_menu_on_escape(UiState& ui) {
    if (ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Escape), false) && !ui.escape_closed_menu) {
        ImGui::CloseCurrentPopup();
        ui.escape_closed_menu = true;
    }
}

// The default font covers Latin-1 only, so menus say "..." rather than an ellipsis.
void file_menu(const EditorView& view, UiState& ui, UiActions& out) {
    if (ImGui::MenuItem("Open mesh...", "Ctrl+O"))
        ask_for_file(view, ui, Purpose::OpenMesh);
    if (ImGui::MenuItem("Save mesh as..."))
        ask_for_file(view, ui, Purpose::SaveMesh);
    ImGui::Separator();
    if (ImGui::MenuItem("Open session..."))
        ask_for_file(view, ui, Purpose::OpenSession);
    if (ImGui::MenuItem("Save session", "Ctrl+S"))
        save_session_or_ask(view, ui, out);
    if (ImGui::MenuItem("Save session as...", "Ctrl+Shift+S"))
        ask_for_file(view, ui, Purpose::SaveSession);
    ImGui::Separator();
    if (ImGui::BeginMenu("Recent files", !ui.recent_files.empty())) {
        std::string chosen;
        for (const std::string& path : ui.recent_files) {
            // The name shows; the full path (after "##") keeps same-named files apart.
            const std::string label = std::filesystem::path(path).filename().string() + "##" + path;
            if (ImGui::MenuItem(label.c_str()))
                chosen = path;
            if (ImGui::IsItemHovered())
                ImGui::SetTooltip("%s", path.c_str());
        }
        ImGui::Separator();
        const bool clear = ImGui::MenuItem("Clear list");
        close_menu_on_escape(ui);
        ImGui::EndMenu();
        if (!chosen.empty() && !request_open(chosen, out))
            ui.status = "cannot open '" + chosen + "': not a mesh or a session";
        if (clear)
            ui.recent_files.clear();
    }
    if (ImGui::MenuItem("Screenshot..."))
        ask_for_file(view, ui, Purpose::Screenshot);
    ImGui::Separator();
    if (ImGui::MenuItem("Quit"))
        request_quit(view, ui, out);
}

void edit_menu(const EditorView& view, UiState& ui, UiActions& out) {
    if (ImGui::MenuItem("Undo", "Ctrl+Z", false, view.editor.can_undo()))
        out.undo = true;
    if (ImGui::MenuItem("Redo", "Ctrl+Shift+Z", false, view.editor.can_redo()))
        out.redo = true;
    ImGui::Separator();
    ImGui::MenuItem("Undo History", nullptr, &ui.show_history);
}

void view_menu(const EditorView& view, UiState& ui, UiActions& out) {
    ImGui::MenuItem("Panels", nullptr, &ui.show_panels);
    ImGui::MenuItem("Help", "H", &ui.show_help);
    ImGui::MenuItem("Vertex colours", nullptr, &ui.show_vertex_colors, view.has_vertex_colors);
    ImGui::Separator();
    // The window's camera is UI state: the menu moves it directly, no command.
    if (ImGui::MenuItem("Fit view", "F") && view.positions().rows() > 0)
        ui.camera.fit_to_points(view.positions());
    if (ImGui::MenuItem("Reset view", "Home"))
        reset_view(view, ui);
    if (ImGui::BeginMenu("Preset views")) {
        for (int i = 0; i < 6; ++i) {
            const std::string key = std::to_string(i + 1);
            if (ImGui::MenuItem(preset_name(kViewPresets[i]), key.c_str()))
                preset_view(ui, kViewPresets[i]);
        }
        close_menu_on_escape(ui);
        ImGui::EndMenu();
    }
    ImGui::MenuItem("Trackball rotation", nullptr, &ui.tools.trackball);
    ImGui::Separator();
    const ViewSettings& v = view.doc().view;
    const bool has_uv = view.doc().uv != nullptr;
    if (ImGui::MenuItem("Wireframe", "Z", v.wireframe))
        out.emit(toggle_view_command(v, ViewToggle::Wireframe));
    if (ImGui::MenuItem("Flat shading", "Shift+Z", v.flat))
        out.emit(toggle_view_command(v, ViewToggle::FlatShading));
    if (ImGui::MenuItem("UV view", nullptr, v.uv_view, has_uv || v.uv_view))
        out.emit(toggle_view_command(v, ViewToggle::UvView));
    if (ImGui::MenuItem("Checkerboard", nullptr, v.checker, has_uv || v.checker))
        out.emit(toggle_view_command(v, ViewToggle::Checker));
    if (!has_uv && ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled))
        ImGui::SetTooltip("Parameterize first (Parameterization panel or p)");
}

// A modal's buttons in one row, the same width.
bool modal_button(const char* label) {
    return ImGui::Button(label, ImVec2(150.0f, 0.0f));
}

void center_next_window() {
    const ImGuiViewport* viewport = ImGui::GetMainViewport();
    ImGui::SetNextWindowPos(viewport->GetCenter(), ImGuiCond_Appearing, ImVec2(0.5f, 0.5f));
}

constexpr const char* kRecoveryPopup = "Restore unsaved session?";
constexpr const char* kQuitPopup = "Quit with unsaved edits?";
constexpr const char* kReplacePopup = "Open with unsaved edits?";

void recovery_dialog(const EditorView& view, UiActions& out) {
    // Never on top of another popup (opening one at the same level would close the other).
    if (!view.recovery_offer.empty() && !ImGui::IsPopupOpen(kRecoveryPopup) &&
        !ImGui::IsPopupOpen(nullptr, ImGuiPopupFlags_AnyPopupId | ImGuiPopupFlags_AnyPopupLevel))
        ImGui::OpenPopup(kRecoveryPopup);
    center_next_window();
    if (!ImGui::BeginPopupModal(kRecoveryPopup, nullptr, ImGuiWindowFlags_AlwaysAutoResize))
        return;
    // The offer says what would come back (commands, mesh, session), as the app words it.
    ImGui::PushTextWrapPos(ImGui::GetCursorPosX() + 480.0f);
    ImGui::TextUnformatted(view.recovery_offer.c_str());
    ImGui::PopTextWrapPos();
    ImGui::Spacing();
    if (modal_button("Restore")) {
        out.restore_recovery = true;
        ImGui::CloseCurrentPopup();
    }
    ImGui::SameLine();
    if (modal_button("Discard")) {
        out.discard_recovery = true;
        ImGui::CloseCurrentPopup();
    }
    ImGui::EndPopup();
}

// The Save / Discard / Cancel question `popup` while `asked` holds; `consequence` says what
// going on does besides. One modal at a time: it opens only when no other popup is open.
// Returns this frame's answer, if any (the popup then closes).
std::optional<UnsavedAnswer> unsaved_question(const char* popup, bool asked, const EditorView& view,
                                              const std::string& consequence) {
    if (asked && !ImGui::IsPopupOpen(popup) &&
        !ImGui::IsPopupOpen(nullptr, ImGuiPopupFlags_AnyPopupId | ImGuiPopupFlags_AnyPopupLevel))
        ImGui::OpenPopup(popup);
    center_next_window();
    if (!ImGui::BeginPopupModal(popup, nullptr, ImGuiWindowFlags_AlwaysAutoResize))
        return std::nullopt;
    if (!asked) {
        // Answered elsewhere (EditorApp::answer_quit, answer_replace): the question goes.
        ImGui::CloseCurrentPopup();
        ImGui::EndPopup();
        return std::nullopt;
    }
    ImGui::TextUnformatted("The session has edits that are not saved.");
    if (!consequence.empty())
        ImGui::TextUnformatted(consequence.c_str());
    ImGui::TextDisabled("Discard removes them for good: the next start will not offer them.");
    ImGui::Spacing();
    std::optional<UnsavedAnswer> answer;
    // "Save" names where it goes; without a session file it asks for one first.
    if (modal_button(view.session_path.empty() ? "Save as..." : "Save"))
        answer = UnsavedAnswer::Save;
    if (!view.session_path.empty() && ImGui::IsItemHovered())
        ImGui::SetTooltip("%s", view.session_path.c_str());
    ImGui::SameLine();
    if (modal_button("Discard"))
        answer = UnsavedAnswer::Discard;
    ImGui::SameLine();
    if (modal_button("Cancel") || ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Escape), false))
        answer = UnsavedAnswer::Cancel;
    if (answer)
        ImGui::CloseCurrentPopup();
    ImGui::EndPopup();
    return answer;
}

void quit_dialog(const EditorView& view, UiState& ui, UiActions& out) {
    if (const auto answer = unsaved_question(kQuitPopup, ui.file_browser.quit_requested, view, ""))
        answer_quit(*answer, view, ui, out);
}

void replace_dialog(const EditorView& view, UiState& ui, UiActions& out) {
    const FileBrowserState::PendingOpen& pending = ui.file_browser.replace_requested;
    const std::string consequence =
        pending.pending() ? "Opening " + std::filesystem::path(pending.path).filename().string() +
                                " replaces the document."
                          : std::string();
    if (const auto answer = unsaved_question(kReplacePopup, pending.pending(), view, consequence))
        answer_replace(*answer, view, ui, out);
}

}  // namespace

void main_menu(const EditorView& view, UiState& ui, UiActions& out) {
    ui.escape_closed_menu = false;
    if (!ImGui::BeginMainMenuBar())
        return;
    if (ImGui::BeginMenu("File")) {
        file_menu(view, ui, out);
        close_menu_on_escape(ui);
        ImGui::EndMenu();
    }
    if (ImGui::BeginMenu("Edit")) {
        edit_menu(view, ui, out);
        close_menu_on_escape(ui);
        ImGui::EndMenu();
    }
    if (ImGui::BeginMenu("View")) {
        view_menu(view, ui, out);
        close_menu_on_escape(ui);
        ImGui::EndMenu();
    }
    ImGui::EndMainMenuBar();
}

void file_dialogs(const EditorView& view, UiState& ui, UiActions& out) {
    const Purpose purpose = ui.file_browser.purpose;
    std::string chosen;
    if (file_browser(ui.file_browser, chosen)) {
        apply_browser_choice(purpose, chosen, out);
        // The quit question's "Save as...": the app quits once this save succeeded.
        if (purpose == Purpose::SaveSession && ui.file_browser.quit_after_save)
            out.quit = true;
        // The replace question's "Save as...": the app opens the file once this save succeeded.
        const FileBrowserState::PendingOpen& next = ui.file_browser.open_after_save;
        if (purpose == Purpose::SaveSession && next.pending())
            apply_browser_choice(next.purpose, next.path, out);
    }
    if (ui.file_browser.purpose == Purpose::None && !ui.file_browser.open_requested) {
        ui.file_browser.quit_after_save = false;  // cancelled, or done
        ui.file_browser.open_after_save = {};
    }
    recovery_dialog(view, out);
    quit_dialog(view, ui, out);
    replace_dialog(view, ui, out);
}

}  // namespace lapedit::ui
