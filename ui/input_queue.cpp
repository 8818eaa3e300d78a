#include "ui/input_queue.h"

#include <cfloat>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <imgui.h>

namespace lapedit::ui {

namespace {

bool either(const InputFrame& f, int left, int right) {
    return f.keys[left] || f.keys[right];
}

}  // namespace

bool InputFrame::ctrl() const {
    return either(*this, GLFW_KEY_LEFT_CONTROL, GLFW_KEY_RIGHT_CONTROL);
}
bool InputFrame::shift() const {
    return either(*this, GLFW_KEY_LEFT_SHIFT, GLFW_KEY_RIGHT_SHIFT);
}
bool InputFrame::alt() const {
    return either(*this, GLFW_KEY_LEFT_ALT, GLFW_KEY_RIGHT_ALT);
}
bool InputFrame::super() const {
    return either(*this, GLFW_KEY_LEFT_SUPER, GLFW_KEY_RIGHT_SUPER);
}

InputFrame InputQueue::next_frame() {
    using T = InputEvent::Type;
    state_.wheel_x = state_.wheel_y = 0;
    state_.chars.clear();
    bool transition = false;  // a button or key changed in this frame
    while (!events_.empty()) {
        const InputEvent& e = events_.front();
        switch (e.type) {
            case T::CursorPos:
            case T::CursorLeave:
            case T::Scroll:
                // After a transition the cursor stays where the transition happened: a press
                // then a motion is seen as a press at the first place, then a drag.
                if (transition)
                    return state_;
                if (e.type == T::Scroll) {
                    state_.wheel_x += e.x;
                    state_.wheel_y += e.y;
                } else {
                    state_.cursor_valid = e.type == T::CursorPos;
                    state_.cursor_x = e.x;
                    state_.cursor_y = e.y;
                }
                break;
            case T::MouseButton:
            case T::Key: {
                const bool button = e.type == T::MouseButton;
                const int limit = button ? InputFrame::kButtons : InputFrame::kKeys;
                if (e.code < 0 || e.code >= limit)
                    break;  // a key ImGui has no slot for
                bool& slot = button ? state_.buttons[e.code] : state_.keys[e.code];
                if (slot == e.down)
                    break;  // no change (a release after a focus loss let go already)
                if (transition)
                    return state_;
                slot = e.down;
                transition = true;
                break;
            }
            case T::Char:
                // Typed characters belong to the key press just taken.
                state_.chars.push_back(static_cast<unsigned int>(e.code));
                break;
            case T::FocusLost:
                if (transition)
                    return state_;
                state_.buttons.fill(false);
                state_.keys.fill(false);
                transition = true;
                break;
        }
        events_.pop_front();
    }
    return state_;
}

void apply_input_frame(const InputFrame& f) {
    ImGuiIO& io = ImGui::GetIO();
    io.MousePos =
        f.cursor_valid ? ImVec2(float(f.cursor_x), float(f.cursor_y)) : ImVec2(-FLT_MAX, -FLT_MAX);
    for (int b = 0; b < InputFrame::kButtons && b < IM_ARRAYSIZE(io.MouseDown); ++b)
        io.MouseDown[b] = f.buttons[b];
    for (int k = 0; k < InputFrame::kKeys && k < IM_ARRAYSIZE(io.KeysDown); ++k)
        io.KeysDown[k] = f.keys[k];
    io.KeyCtrl = f.ctrl();
    io.KeyShift = f.shift();
    io.KeyAlt = f.alt();
    io.KeySuper = f.super();
    io.MouseWheelH += float(f.wheel_x);
    io.MouseWheel += float(f.wheel_y);
    for (const unsigned int c : f.chars)
        io.AddInputCharacter(c);
}

}  // namespace lapedit::ui
