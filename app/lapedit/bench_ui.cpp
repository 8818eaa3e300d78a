#include "app/lapedit/bench_ui.h"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <memory>

#include <imgui.h>
#include <imgui_impl_opengl3.h>
#include <nlohmann/json.hpp>

#include "app/lapedit/editor_app.h"
#include "engine/geometry/io/io.h"
#include "engine/render/context.h"
#include "engine/render/render_target.h"

namespace lapedit {
namespace {

namespace fs = std::filesystem;
using UiClock = std::chrono::steady_clock;

double median_of(std::vector<double> v) {
    if (v.empty())
        return 0;
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
}

// The editor as the window runs it, in an offscreen framebuffer: the ImGui context and its
// OpenGL backend around one EditorApp.
class HeadlessLoop {
public:
    HeadlessLoop(AppOptions options, int width, int height)
        : width_(width), height_(height), context_(create_headless_context(width, height)) {
        ImGui::CreateContext();
        ImGui::GetIO().IniFilename = nullptr;
        ImGui_ImplOpenGL3_Init("#version 330 core");
        target_ = std::make_unique<RenderTarget>(width, height, 0);
        app_ = std::make_unique<EditorApp>(std::move(options));
    }
    ~HeadlessLoop() {
        app_.reset();
        target_.reset();
        ImGui_ImplOpenGL3_Shutdown();
        ImGui::DestroyContext();
    }
    HeadlessLoop(const HeadlessLoop&) = delete;
    HeadlessLoop& operator=(const HeadlessLoop&) = delete;

    EditorApp& app() { return *app_; }

    //! One frame; returns its wall time in ms.
    double frame() {
        const auto start = UiClock::now();
        ImGuiIO& io = ImGui::GetIO();
        io.DisplaySize = ImVec2(float(width_), float(height_));
        io.DisplayFramebufferScale = ImVec2(1, 1);
        io.DeltaTime = 1.0f / 60.0f;
        ImGui_ImplOpenGL3_NewFrame();
        app_->frame({width_, height_, width_, height_, target_->framebuffer_id()});
        return std::chrono::duration<double, std::milli>(UiClock::now() - start).count();
    }

private:
    int width_, height_;
    std::unique_ptr<RenderContext> context_;
    std::unique_ptr<RenderTarget> target_;
    std::unique_ptr<EditorApp> app_;
};

}  // namespace

UiFrameFigures ui_frame_figures(const Mesh& mesh, const std::vector<int>& fixed,
                                const std::vector<int>& handles, int idle_frames) {
    UiFrameFigures f;
    const fs::path dir =
        fs::temp_directory_path() /
        ("lapedit-bench-ui-" + std::to_string(UiClock::now().time_since_epoch().count()));
    try {
        fs::create_directories(dir);
        const std::string mesh_path = (dir / "mesh.off").string();
        write_mesh(mesh, mesh_path);
        AppOptions o;
        o.mesh_path = mesh_path;
        o.state_dir = dir / "state";
        o.autosave = false;
        HeadlessLoop loop(o, 1280, 800);
        for (int i = 0; i < 3; ++i)
            loop.frame();  // the first frames upload the mesh
        std::vector<double> idle;
        for (int i = 0; i < idle_frames; ++i)
            idle.push_back(loop.frame());
        Editor& editor = loop.app().editor();
        // The anchors in one command (a group), so one structure is prepared: each add_anchor
        // is a commit, and commits are never dropped, so 26 of them would prepare 26.
        std::vector<int> anchors = fixed;
        anchors.insert(anchors.end(), handles.begin(), handles.end());
        editor.execute(setting_command(DeformOptionId::Method, std::string("laplacian")));
        editor.execute(AddGroupCommand{.vertices = anchors, .kind = AnchorKind::Handle});
        std::vector<double> preparing;
        const auto start = UiClock::now();
        while (editor.busy()) {
            const bool was_preparing = editor.solve_status().phase == SolveStatus::Phase::Preparing;
            const double ms = loop.frame();
            if (was_preparing && editor.solve_status().phase == SolveStatus::Phase::Preparing)
                preparing.push_back(ms);
        }
        f.prepare_s = std::chrono::duration<double>(UiClock::now() - start).count();
        f.idle_ms = median_of(idle);
        f.preparing_ms = median_of(preparing);
        f.idle_frames = static_cast<int>(idle.size());
        f.preparing_frames = static_cast<int>(preparing.size());
        if (preparing.empty())
            f.skipped = "no frame ran while preparing";
    } catch (const std::exception& e) {
        f.skipped = e.what();
    }
    std::error_code ignored;
    fs::remove_all(dir, ignored);
    return f;
}

}  // namespace lapedit
