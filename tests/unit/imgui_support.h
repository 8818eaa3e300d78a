#pragma once

//! \file Dear ImGui without a backend, for the ui tests: a context with a display size and a
//! built font atlas (NewFrame needs both), and an error callback that collects messages.

#include <cstdarg>
#include <cstdio>
#include <string>
#include <vector>

#include <imgui.h>

namespace lapedit::test {

//! Creates and returns a current ImGui context of width × height at 60 Hz, no ini file.
inline ImGuiContext* create_headless_imgui(float width = 1280, float height = 800) {
    ImGuiContext* context = ImGui::CreateContext();
    ImGuiIO& io = ImGui::GetIO();
    io.DisplaySize = ImVec2(width, height);
    io.DeltaTime = 1.0f / 60.0f;
    io.IniFilename = nullptr;
    unsigned char* pixels = nullptr;
    int w = 0, h = 0;
    io.Fonts->GetTexDataAsRGBA32(&pixels, &w, &h);
    return context;
}

//! An ImGuiErrorLogCallback that appends each message to the std::vector<std::string> at
//! `user` (for ImGui::ErrorCheckEndFrameRecover).
inline void collect_imgui_error(void* user, const char* fmt, ...) {
    char text[512];
    va_list args;
    va_start(args, fmt);
    std::vsnprintf(text, sizeof text, fmt, args);
    va_end(args);
    static_cast<std::vector<std::string>*>(user)->push_back(text);
}

}  // namespace lapedit::test
