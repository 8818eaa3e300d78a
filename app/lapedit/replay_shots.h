#pragma once

//! \file The images `lapedit replay` writes: the headless renderer a batch shares, the check of
//! a session's screenshot names and sizes before it runs, and one image written and reported.

#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "app/lapedit/replay.h"
#include "app/lapedit/replay_output.h"
#include "engine/edit/persistence/session.h"
#include "engine/render/image.h"

namespace lapedit {

class Editor;
class RenderContext;
class Renderer;
class DocumentScene;

//! The range of an image's width and height (`--size`, the `screenshot` command's).
inline constexpr int kMinImageSide = 16;
inline constexpr int kMaxImageSide = 8192;

//! The GL side of replay, shared by every session of a batch: one headless context and one
//! Renderer, made on the first image, so `--screenshots none` never touches GL.
class ShotRenderer {
public:
    ShotRenderer();
    ~ShotRenderer();
    ShotRenderer(const ShotRenderer&) = delete;
    ShotRenderer& operator=(const ShotRenderer&) = delete;

    //! Makes the context and the renderer if there are none yet (so their setup is not
    //! counted in the first image's time).
    //! \throw RenderException (InvalidInputException in a build without the render engine).
    void prepare(int width, int height);

    //! The image of `editor`'s document now, as the editor window would draw it.
    Image render(const Editor& editor, int width, int height);

    //! Drops the scene bound to a session's Editor (before that Editor goes away).
    void end_session();

    //! GL_VERSION / GL_RENDERER once a context exists, else "".
    const std::string& description() const { return description_; }
    //! Milliseconds it took to make the context and the renderer (0 before).
    double setup_ms() const { return setup_ms_; }

private:
    std::string description_;
    double setup_ms_ = 0;
#ifdef LAPEDIT_HAVE_SCENE
    void make_context(int width, int height);

    // Destroyed in reverse: the scene, then the renderer while its context still exists.
    std::unique_ptr<RenderContext> context_;
    std::unique_ptr<Renderer> renderer_;
    std::unique_ptr<DocumentScene> scene_;
    const Editor* scene_editor_ = nullptr;
    std::string error_;
#endif
};

//! Unbinds the renderer from a session's Editor however the session ends.
struct SessionScope {
    ShotRenderer& renderer;
    ~SessionScope() { renderer.end_session(); }
};

//! What check_screenshot_names() found out about a session's screenshots.
struct ScreenshotPlan {
    //! Screenshots some later `beside` shows, each with the index of the last command that does.
    std::map<std::string, size_t> kept;
    //! "command i (screenshot): " per screenshot name, to start messages about it.
    std::map<std::string, std::string> where;
};

//! Checks the names and sizes of the session's screenshots before anything runs: a duplicate
//! would overwrite an earlier image, a reserved name one of replay's own files (or its staging
//! folders, manifest and marker: `.replay-…`, `.lapedit…`); a `beside` must name an earlier
//! screenshot of the same height; one image (a `beside` one as wide as both) and the images kept
//! at once for later `beside`s stay within their pixel budgets.
//! \throw InvalidInputException naming the command and what is wrong.
ScreenshotPlan check_screenshot_names(const Session& session, const ReplayOptions& options);

//! "shots/007_move_anchor.png": the index padded to the width of the last one (at least 3).
std::string every_shot_name(size_t index, size_t count, const std::string& type);

//! Renders the editor's document into the staged `name` and records it in the report.
//! `left`, if given, is drawn to the image's left (a screenshot's `beside`).
//! \return the image without `left`: what a later `beside` shows of this state.
Image write_shot(ShotRenderer& renderer, const Editor& editor, const StagedOutput& out,
                 const std::string& name, int width, int height, nlohmann::json command,
                 nlohmann::json& report, const Image* left = nullptr);

}  // namespace lapedit
