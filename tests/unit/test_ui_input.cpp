// The input queue between the window's callbacks and ImGui (ui/input_queue.h): every press,
// release and modifier survives however many events one slow frame collects, each transition
// in a frame of its own; and through a headless ImGui, a click then a quick press is a click
// then a second press (not one long press), Ctrl+Z pressed 12 ms apart is a chord, and a
// shift-click sees Shift.

#include <vector>

#include <gtest/gtest.h>
#include <imgui.h>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include "tests/unit/imgui_support.h"
#include "ui/input_queue.h"

using namespace lapedit::ui;
using Type = InputEvent::Type;

namespace {

InputEvent move(double x, double y) {
    return {.type = Type::CursorPos, .x = x, .y = y};
}
InputEvent button(int b, bool down) {
    return {.type = Type::MouseButton, .code = b, .down = down};
}
InputEvent key(int k, bool down) {
    return {.type = Type::Key, .code = k, .down = down};
}

//! Drains the queue, one InputFrame per frame.
std::vector<InputFrame> drain(InputQueue& q) {
    std::vector<InputFrame> frames;
    while (!q.empty())
        frames.push_back(q.next_frame());
    return frames;
}

}  // namespace

TEST(InputQueue, a_click_then_a_press_in_one_frame_time_are_three_transitions) {
    InputQueue q;
    q.push(move(10, 20));
    q.push(button(0, true));
    q.push(button(0, false));
    q.push(button(0, true));  // 30 ms later: the same slow frame
    q.push(move(40, 20));
    const auto f = drain(q);
    ASSERT_EQ(f.size(), 4u);
    // The press is seen where it happened, with the moves before it.
    EXPECT_TRUE(f[0].buttons[0]);
    EXPECT_EQ(f[0].cursor_x, 10);
    EXPECT_FALSE(f[1].buttons[0]);
    EXPECT_TRUE(f[2].buttons[0]);
    EXPECT_EQ(f[2].cursor_x, 10);  // not yet moved: the motion is the next frame's
    EXPECT_TRUE(f[3].buttons[0]);
    EXPECT_EQ(f[3].cursor_x, 40);
}

TEST(InputQueue, a_fast_chord_keeps_its_modifier_down_for_the_key) {
    InputQueue q;
    for (const auto& e : {key(GLFW_KEY_LEFT_CONTROL, true), key('Z', true), key('Z', false),
                          key(GLFW_KEY_LEFT_CONTROL, false)})
        q.push(e);
    const auto f = drain(q);
    ASSERT_EQ(f.size(), 4u);
    EXPECT_TRUE(f[0].ctrl());
    EXPECT_FALSE(f[0].keys['Z']);
    EXPECT_TRUE(f[1].ctrl());
    EXPECT_TRUE(f[1].keys['Z']);
    EXPECT_TRUE(f[2].ctrl());
    EXPECT_FALSE(f[2].keys['Z']);
    EXPECT_FALSE(f[3].ctrl());
}

TEST(InputQueue, moves_coalesce_and_events_that_change_nothing_take_no_frame) {
    InputQueue q;
    for (int i = 0; i < 50; ++i)
        q.push(move(i, 2 * i));
    q.push(key('A', false));  // released without a press (a focus change): no transition
    q.push({.type = Type::Scroll, .y = 1});
    q.push({.type = Type::Scroll, .y = 2});
    const auto f = drain(q);
    ASSERT_EQ(f.size(), 1u);
    EXPECT_EQ(f[0].cursor_x, 49);
    EXPECT_EQ(f[0].cursor_y, 98);
    EXPECT_EQ(f[0].wheel_y, 3);
    // The wheel is per frame; the rest is state.
    EXPECT_EQ(q.next_frame().wheel_y, 0);
    EXPECT_EQ(q.state().cursor_x, 49);
}

TEST(InputQueue, typed_characters_come_with_their_key_and_focus_loss_lets_go) {
    InputQueue q;
    q.push(move(5, 5));
    q.push(key('A', true));
    q.push({.type = Type::Char, .code = 'a'});
    q.push(key('A', false));
    q.push(button(1, true));
    q.push({.type = Type::FocusLost});
    q.push({.type = Type::CursorLeave});
    const auto f = drain(q);
    ASSERT_EQ(f.size(), 5u);  // the leave waits for the frame after the focus loss
    EXPECT_EQ(f[0].chars, (std::vector<unsigned int>{'a'}));
    EXPECT_TRUE(f[0].keys['A']);
    EXPECT_TRUE(f[1].chars.empty());
    EXPECT_TRUE(f[2].buttons[1]);
    EXPECT_FALSE(f[3].buttons[1]);
    EXPECT_TRUE(f[3].cursor_valid);
    EXPECT_FALSE(f[4].cursor_valid);
}

TEST(InputQueue, a_frame_with_nothing_queued_repeats_no_character_or_wheel_step) {
    InputQueue q;
    q.push(key('C', true));
    q.push({.type = Type::Char, .code = 'c'});
    q.push({.type = Type::Scroll, .y = 1});
    const InputFrame typed = q.next_frame();
    EXPECT_EQ(typed.chars, (std::vector<unsigned int>{'c'}));
    ASSERT_TRUE(q.empty() || q.size() == 1u);
    while (!q.empty())
        q.next_frame();  // the scroll, after the transition
    const InputFrame idle = q.next_frame();
    EXPECT_TRUE(idle.chars.empty());
    EXPECT_EQ(idle.wheel_y, 0);
    EXPECT_TRUE(idle.keys['C']) << "held keys stay held";
}

// Through ImGui: what a frame loop that applies one InputFrame per frame makes of the events.
class InputThroughImGui : public ::testing::Test {
protected:
    void SetUp() override { lapedit::test::create_headless_imgui(800, 600); }
    void TearDown() override { ImGui::DestroyContext(); }
    struct Seen {
        bool clicked = false, released = false, ctrl = false, shift = false, z_pressed = false;
    };
    //! Runs frames until the queue is empty (and one more); what each frame saw.
    std::vector<Seen> run(InputQueue& q) {
        std::vector<Seen> seen;
        do {
            apply_input_frame(q.next_frame());
            ImGui::NewFrame();
            const ImGuiIO& io = ImGui::GetIO();
            seen.push_back({ImGui::IsMouseClicked(0), ImGui::IsMouseReleased(0), io.KeyCtrl,
                            io.KeyShift, ImGui::IsKeyPressed('Z', false)});
            ImGui::Render();
        } while (!q.empty());
        return seen;
    }
};

TEST_F(InputThroughImGui, a_click_and_a_press_30_ms_apart_are_two_presses) {
    InputQueue q;
    q.push(move(100, 100));
    q.push(button(0, true));
    q.push(button(0, false));
    q.push(button(0, true));
    const auto seen = run(q);
    int clicks = 0, releases = 0;
    for (const Seen& s : seen) {
        clicks += s.clicked;
        releases += s.released;
    }
    EXPECT_EQ(clicks, 2);
    EXPECT_EQ(releases, 1);
    EXPECT_TRUE(ImGui::GetIO().MouseDown[0]);
}

TEST_F(InputThroughImGui, ctrl_z_at_12_ms_and_a_shift_click_keep_their_modifiers) {
    InputQueue q;
    q.push(key(GLFW_KEY_LEFT_CONTROL, true));
    q.push(key('Z', true));
    q.push(key('Z', false));
    q.push(key(GLFW_KEY_LEFT_CONTROL, false));
    q.push(key(GLFW_KEY_RIGHT_SHIFT, true));
    q.push(move(50, 60));
    q.push(button(0, true));
    q.push(button(0, false));
    q.push(key(GLFW_KEY_RIGHT_SHIFT, false));
    const auto seen = run(q);
    int chords = 0, shift_clicks = 0, plain_clicks = 0;
    for (const Seen& s : seen) {
        chords += s.z_pressed && s.ctrl;
        shift_clicks += s.clicked && s.shift;
        plain_clicks += s.clicked && !s.shift;
    }
    EXPECT_EQ(chords, 1);
    EXPECT_EQ(shift_clicks, 1);
    EXPECT_EQ(plain_clicks, 0);
}

TEST_F(InputThroughImGui, without_the_queue_one_frame_merges_the_click_into_the_press) {
    // The failure the queue prevents: the state at the end of the slow frame is "down", so
    // ImGui sees one press that never ended (a click that became a drag).
    InputQueue q;
    q.push(move(100, 100));
    q.push(button(0, true));
    q.push(button(0, false));
    q.push(button(0, true));
    InputFrame merged;
    while (!q.empty())
        merged = q.next_frame();
    int clicks = 0;
    for (int i = 0; i < 3; ++i) {
        apply_input_frame(merged);
        ImGui::NewFrame();
        clicks += ImGui::IsMouseClicked(0);
        ImGui::Render();
    }
    EXPECT_EQ(clicks, 1);
}
