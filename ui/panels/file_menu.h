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

//! A dialog is open or about to open (the quit or replace question, the recovery offer, the
//! file browser): keys are theirs, shortcuts wait.
bool dialog_open(const EditorView& view, const UiState& ui);

//! The answers to the questions asked with unsaved edits (quitting, replacing the document).
enum class UnsavedAnswer {
    Save,     //!< save the session (asking for a file the first time), go on once it saved
    Discard,  //!< go on, and remove the recovery file: the next start offers nothing back
    Cancel,   //!< stay: nothing changes
};
using QuitAnswer = UnsavedAnswer;

//! What an answer to the quit question does; the question closes either way.
void answer_quit(QuitAnswer answer, const EditorView& view, UiState& ui, UiActions& out);

//! The one gate of every door that replaces the document (File > Open mesh and Open session,
//! Recent files, a drop): with unsaved edits, an open in `out` that is not already an answer
//! (out.discard_edits, or out.save_session first) is taken out of `out` and waits in
//! ui.file_browser.replace_requested for Save / Discard / Cancel (file_dialogs asks). The app
//! runs it on every UiActions before executing them. Returns whether it asked.
bool ask_before_replacing(const EditorView& view, UiState& ui, UiActions& out);

//! What an answer to the replace question does; the question closes either way. Save: the
//! session is saved (the "Save session as" browser first when it has no file) and the file
//! opens once that save succeeded; Discard: it opens, and the edits and their recovery file
//! go; Cancel: nothing opens.
void answer_replace(UnsavedAnswer answer, const EditorView& view, UiState& ui, UiActions& out);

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
