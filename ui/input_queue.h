#pragma once

//! \file Input events queued between the window system and Dear ImGui. ImGui 1.86 samples the
//! mouse buttons, the keys and the modifiers once per frame, so two transitions inside one
//! slow frame (a release and the next press, Ctrl and Z pressed 12 ms apart, Shift released
//! right after a click) would merge or vanish. The window's callbacks push every event here;
//! each frame takes events up to the second transition (a button or key going up or down) and
//! leaves the rest for the next frame, so every transition is seen by one frame of its own,
//! with the cursor where it was and the modifiers as they were.

#include <array>
#include <cstddef>
#include <deque>
#include <vector>

namespace lapedit::ui {

struct InputEvent {
    enum class Type {
        CursorPos,    //!< x, y in window units
        CursorLeave,  //!< the cursor left the window (ImGui sees no mouse)
        MouseButton,  //!< code: 0 left, 1 right, 2 middle, ...; down
        Key,          //!< code: the GLFW key code; down (key repeats are not events here)
        Char,         //!< code: a Unicode code point typed
        Scroll,       //!< x, y wheel offsets
        FocusLost,    //!< the window lost the keyboard: every key and button is let go
    };
    Type type = Type::CursorPos;
    double x = 0, y = 0;
    int code = 0;
    bool down = false;
};

//! What ImGui is told in one frame: the state after the frame's events.
struct InputFrame {
    static constexpr int kKeys = 512;  //!< ImGui 1.86's io.KeysDown size
    static constexpr int kButtons = 5;
    bool cursor_valid = false;
    double cursor_x = 0, cursor_y = 0;
    std::array<bool, kButtons> buttons{};
    std::array<bool, kKeys> keys{};
    double wheel_x = 0, wheel_y = 0;  //!< this frame's scrolling (not cumulative)
    std::vector<unsigned int> chars;  //!< typed this frame
    bool ctrl() const;
    bool shift() const;
    bool alt() const;
    bool super() const;
};

class InputQueue {
public:
    void push(const InputEvent& event) { events_.push_back(event); }
    bool empty() const { return events_.empty(); }
    std::size_t size() const { return events_.size(); }

    //! Takes this frame's events: every event up to (not including) the one after the first
    //! transition that would be a second transition, a cursor motion or a scroll. Returns the
    //! resulting state; the untaken events stay queued for the next frames. With nothing
    //! queued it is the held state without the last frame's characters and wheel steps (a
    //! frame applies each of those once).
    InputFrame next_frame();
    //! The state after the last next_frame(), without taking anything.
    const InputFrame& state() const { return state_; }

private:
    std::deque<InputEvent> events_;
    InputFrame state_;
};

//! Writes `frame` into the current ImGui context's IO (mouse position and buttons, io.KeysDown
//! indexed by GLFW key codes as the GLFW backend does, the modifiers from the modifier keys,
//! wheel, typed characters). Call after the platform backend's NewFrame, before ImGui's.
void apply_input_frame(const InputFrame& frame);

}  // namespace lapedit::ui
