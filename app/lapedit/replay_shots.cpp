#include "app/lapedit/replay_shots.h"

#include <chrono>
#include <set>
#include <utility>

#include "app/lapedit/replay_report.h"
#include "engine/edit/editor.h"
#include "engine/geometry/core/exceptions.h"

#ifdef LAPEDIT_HAVE_SCENE
#include "engine/render/context.h"
#include "engine/render/render_error.h"
#include "engine/render/renderer.h"
#include "engine/scene/document_scene.h"
#endif

namespace lapedit {
namespace {

using nlohmann::json;

// Files replay itself writes into DIR: a screenshot may not take their names.
const std::set<std::string> kReservedNames = {"final.off", "final.png",   "field.txt",
                                              "uv.txt",    "report.json", "shots"};
// Pixels of one image (a `beside` image is as wide as both), and of the images kept at once
// for a later `beside`: one image of the largest --size each.
constexpr std::int64_t kMaxImagePixels = std::int64_t{kMaxImageSide} * kMaxImageSide;
constexpr std::int64_t kMaxKeptPixels = std::int64_t{kMaxImageSide} * kMaxImageSide;

#ifndef LAPEDIT_HAVE_SCENE
[[noreturn]] void render_unavailable() {
    throw InvalidInputException(
        "replay: this lapedit was built without the render engine (LAPEDIT_BUILD_GUI=OFF) "
        "and cannot write screenshots; use --screenshots none");
}
#endif

}  // namespace

ShotRenderer::ShotRenderer() = default;
ShotRenderer::~ShotRenderer() = default;

void ShotRenderer::prepare(int width, int height) {
#ifdef LAPEDIT_HAVE_SCENE
    make_context(width, height);
#else
    render_unavailable();
#endif
}

Image ShotRenderer::render(const Editor& editor, int width, int height) {
#ifdef LAPEDIT_HAVE_SCENE
    make_context(width, height);
    if (!scene_ || scene_editor_ != &editor) {
        scene_ = std::make_unique<DocumentScene>(editor, *renderer_);
        scene_editor_ = &editor;
    }
    return render_document(*scene_, *renderer_, width, height);
#else
    (void)editor, (void)width, (void)height;
    render_unavailable();
#endif
}

void ShotRenderer::end_session() {
#ifdef LAPEDIT_HAVE_SCENE
    scene_.reset();
    scene_editor_ = nullptr;
#endif
}

#ifdef LAPEDIT_HAVE_SCENE
void ShotRenderer::make_context(int width, int height) {
    if (context_)
        return;
    // A failure is remembered: the next session of a batch reports it without retrying.
    if (!error_.empty())
        throw RenderException(error_);
    const auto start = std::chrono::steady_clock::now();
    try {
        context_ = create_headless_context(width, height);
        renderer_ = std::make_unique<Renderer>();
        description_ = context_->description();
        setup_ms_ = ms_since(start);
    } catch (const Exception& e) {
        renderer_.reset();
        context_.reset();
        error_ = std::string("replay: cannot render screenshots: ") + e.what() +
                 " (--screenshots none replays without images)";
        throw RenderException(error_);
    }
}
#endif

ScreenshotPlan check_screenshot_names(const Session& session, const ReplayOptions& options) {
    ScreenshotPlan plan;
    for (size_t i = 0; i < session.commands.size(); ++i) {
        const CommandJson& c = session.commands[i];
        if (c["type"] == "screenshot" && c.contains("beside"))
            plan.kept[c["beside"].get<std::string>()] = i;
    }
    std::map<std::string, std::pair<int, int>> sizes;  // earlier screenshots: width, height
    std::int64_t held = 0;  // pixels of the images kept for a later `beside`
    const auto budget = [](std::int64_t pixels) {
        return std::to_string(pixels) + " pixels (" + std::to_string(kMaxImageSide) + "x" +
               std::to_string(kMaxImageSide) + ")";
    };
    for (size_t i = 0; i < session.commands.size(); ++i) {
        const CommandJson& c = session.commands[i];
        if (c["type"] != "screenshot")
            continue;
        const std::string name = c["name"].get<std::string>();
        const std::string where = "replay: command " + std::to_string(i) + " (screenshot): ";
        if (kReservedNames.count(name))
            throw InvalidInputException(where + "\"" + name + "\" is a name replay writes itself");
        if (name.rfind(".replay-", 0) == 0 || name.rfind(".lapedit", 0) == 0) {
            throw InvalidInputException(where + "\"" + name +
                                        "\": names starting with \".replay-\" or \".lapedit\" are "
                                        "replay's own (its staging folders and manifest)");
        }
        const int width = c.value("width", options.width);
        const int height = c.value("height", options.height);
        std::int64_t pixels = std::int64_t{width} * height;
        if (c.contains("beside")) {
            const std::string beside = c["beside"].get<std::string>();
            const auto it = sizes.find(beside);
            if (it == sizes.end()) {
                throw InvalidInputException(where + "\"beside\": \"" + beside +
                                            "\" is not an earlier screenshot of the session");
            }
            if (it->second.second != height) {
                throw InvalidInputException(where + "\"beside\": \"" + beside + "\" is " +
                                            std::to_string(it->second.second) +
                                            " pixels high, this one " + std::to_string(height));
            }
            const int total = it->second.first + width;
            pixels = std::int64_t{total} * height;
            if (pixels > kMaxImagePixels) {
                throw InvalidInputException(
                    where + "\"" + name + "\" beside \"" + beside + "\" is a " +
                    std::to_string(total) + "x" + std::to_string(height) + " image, " +
                    std::to_string(pixels) + " pixels, over the budget of one image, " +
                    budget(kMaxImagePixels));
            }
            if (plan.kept.at(beside) == i)
                held -= std::int64_t{it->second.first} * it->second.second;
        }
        if (!sizes.emplace(name, std::pair{width, height}).second) {
            throw InvalidInputException(where + "\"" + name +
                                        "\" is the name of an earlier screenshot");
        }
        if (plan.kept.count(name)) {
            held += std::int64_t{width} * height;
            if (held > kMaxKeptPixels) {
                throw InvalidInputException(
                    where + "keeping \"" + name + "\" for a later \"beside\" holds " +
                    std::to_string(held) + " pixels of images at once, over the budget of " +
                    budget(kMaxKeptPixels));
            }
        }
        plan.where[name] = "command " + std::to_string(i) + " (screenshot): ";
    }
    return plan;
}

std::string every_shot_name(size_t index, size_t count, const std::string& type) {
    const size_t digits = std::max<size_t>(3, std::to_string(count - 1).size());
    std::string number = std::to_string(index);
    number.insert(0, digits - number.size(), '0');
    return "shots/" + number + "_" + type + ".png";
}

Image write_shot(ShotRenderer& renderer, const Editor& editor, const StagedOutput& out,
                 const std::string& name, int width, int height, json command, json& report,
                 const Image* left) {
    renderer.prepare(width, height);
    const auto t = std::chrono::steady_clock::now();
    Image image = renderer.render(editor, width, height);
    const double render_ms = ms_since(t);
    Image written = left ? side_by_side(*left, image) : Image();
    const auto w = std::chrono::steady_clock::now();
    write_png(out.path(name), left ? written : image);
    report["screenshots"].push_back({{"name", name},
                                     {"command", std::move(command)},
                                     {"width", left ? written.width : width},
                                     {"height", height},
                                     {"ms", render_ms},
                                     {"write_ms", ms_since(w)}});
    return image;  // without `left`: what a later `beside` shows of this state
}

}  // namespace lapedit
