#pragma once

//! \file What the File and View menus (and the keys and drops that do the same) turn into:
//! small functions over UiState and UiActions, so that the menus stay thin and these are
//! tested without clicking.

#include <string>
#include <vector>

#include "ui/actions.h"
#include "ui/editor_view.h"
#include "ui/ui_state.h"

namespace lapedit::ui {

//! Opening `path`: a session (.json) into out.open_session, a mesh format into out.open_mesh.
//! Returns false (and sets nothing) for another extension.
bool request_open(const std::string& path, UiActions& out);

//! Paths dropped on the window: the first one request_open takes. Returns false, with a line
//! for the status bar in `status`, when none can be opened.
bool open_dropped_files(const std::vector<std::string>& paths, UiActions& out, std::string& status);

//! Opens the file browser for `purpose`, proposing default_save_name() for saves (for a
//! session already saved, its file name).
void ask_for_file(const EditorView& view, UiState& ui, FileBrowserState::Purpose purpose);

//! File > Save session and Ctrl+S: to view.session_path when the session has one, else the
//! "Save session as" browser.
void save_session_or_ask(const EditorView& view, UiState& ui, UiActions& out);

//! The one quit path (File > Quit, Ctrl+Q, the window's close button): quit at once when
//! nothing is unsaved, else ask Save / Discard / Cancel (file_dialogs asks).
void request_quit(const EditorView& view, UiState& ui, UiActions& out);

//! A dialog is open or about to open (the quit question, the recovery offer, the file
//! browser): keys are theirs, shortcuts wait.
bool dialog_open(const EditorView& view, const UiState& ui);

//! The answers to the quit question.
enum class QuitAnswer {
    Save,     //!< save the session (asking for a file the first time), quit once it saved
    Discard,  //!< quit, and remove the recovery file: the next start offers nothing back
    Cancel,   //!< stay
};
//! What an answer does; the question closes either way.
void answer_quit(QuitAnswer answer, const EditorView& view, UiState& ui, UiActions& out);

//! The browser confirmed `path` for `purpose`: the matching request in `out`.
void apply_browser_choice(FileBrowserState::Purpose purpose, const std::string& path,
                          UiActions& out);

//! The drawing options the View menu toggles, each through a `set_view` command.
enum class ViewToggle { Wireframe, FlatShading, UvView, Checker };

//! The `set_view` command that flips `which` in `current`.
Command toggle_view_command(const ViewSettings& current, ViewToggle which);

//! The camera presets in the order of the keys 1-6 and the View menu.
inline constexpr ViewPreset kViewPresets[] = {ViewPreset::Front, ViewPreset::Back,
                                              ViewPreset::Left,  ViewPreset::Right,
                                              ViewPreset::Top,   ViewPreset::Bottom};
const char* preset_name(ViewPreset preset);

}  // namespace lapedit::ui
