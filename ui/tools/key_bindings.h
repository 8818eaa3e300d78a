#pragma once

//! \file The one table of the editor's keys. key_bindings() runs it, the help window (H) and
//! docs/editor.md list it, so a key is bound, shown and documented in one place.

#include <span>
#include <string>
#include <vector>

#include "ui/actions.h"
#include "ui/editor_view.h"
#include "ui/ui_state.h"

namespace lapedit::ui {

//! One key with its modifiers (key codes are the backend's: GLFW's, letters and digits their
//! ASCII capitals). Ctrl and Alt must match; Shift must match unless `any_shift`.
struct KeyChord {
    int key = 0;
    bool ctrl = false;
    bool shift = false;
    bool alt = false;
    bool any_shift = false;
};

//! When a binding listens.
enum class KeyScope {
    //! Also with a menu open (the chords the menus offer: undo, redo, open, save, quit).
    Chord,
    //! With no menu open and no group transform running.
    View,
    //! While a group transform runs (G, R, S with an active group): these and nothing else.
    Transform,
};

//! What a binding's function gets: the frame's view and state, and the key that fired.
struct KeyCall {
    const EditorView& view;
    UiState& ui;
    UiActions& out;
    int key = 0;
    bool shift = false;
    //! Transform scope: the transform changed (a new preview is due).
    bool changed = false;
    //! The transform ended (confirmed or cancelled): later bindings do not run this frame.
    bool done = false;
};

struct KeyBinding {
    const char* section;  //!< the help window's heading
    const char* keys;     //!< as the help window and docs/editor.md show them
    const char* action;   //!< what they do
    KeyScope scope;
    std::vector<KeyChord> chords;
    void (*run)(KeyCall& call);
    bool repeat = false;  //!< held down, it repeats
};

//! Every key the editor binds, in the help window's order.
std::span<const KeyBinding> key_table();

//! The tool and mode line the viewport shows at its top-left corner (UTF-8): the tool ("Box
//! select") and the active group, or the transform running ("Rotate Z", "Rotate Z: 45°" once a
//! value is typed; the gizmo shows this beside the cursor too). The plain select tool with no
//! group active is "Select", which the viewport leaves out.
std::string tool_mode_line(const EditorView& view, const UiState& ui);

}  // namespace lapedit::ui
