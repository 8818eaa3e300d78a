#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "app/lapedit/editor_app.h"
#include "engine/edit/persistence/sha256.h"
#include "engine/geometry/core/exceptions.h"
#include "engine/geometry/io/io.h"
#include "engine/geometry/mesh/normals.h"
#include "engine/geometry/mesh/shapes.h"
#include "engine/geometry/operators/laplacian.h"
#include "ui/file_browser.h"
#include "ui/panels/file_menu.h"

// EditorApp's files: opening and saving meshes and sessions (a document is built completely
// before it replaces the current one), the recovery file, Recent files and the preferences.
// The frame, input and drawing are editor_app.cpp's.

namespace lapedit {
namespace {

namespace fs = std::filesystem;

constexpr size_t kMaxRecentFiles = 10;

double bounding_box_diagonal(const MatrixXd& V) {
    if (V.rows() == 0)
        return 1.0;
    const double d = (V.colwise().maxCoeff() - V.colwise().minCoeff()).norm();
    return d > 0 ? d : 1.0;
}

//! The JSON of one of the editor's own state files (Recent files, preferences); discarded
//! when it is missing or damaged: neither is worth an error, the defaults serve.
nlohmann::json read_state_file(const fs::path& file) {
    std::ifstream in(file);
    if (!in)
        return nlohmann::json::value_t::discarded;
    return nlohmann::json::parse(in, nullptr, false);
}

//! Writes one of the editor's state files into `dir`; not being able to remember it must not
//! stop the editor.
void write_state_file(const fs::path& dir, const char* name, const nlohmann::json& j) {
    try {
        fs::create_directories(dir);
        write_file_atomically((dir / name).string(), j.dump(2) + "\n");
    } catch (const std::exception&) {
    }
}

}  // namespace

//! A mesh and its editor, built completely before anything the person has is replaced.
struct EditorApp::Opened {
    std::unique_ptr<Editor> editor;
    std::string sha256;
    MatrixXd vertex_colors;  //!< the file's (PLY), #V by 3; 0 rows: none
};

void EditorApp::open_first_document() {
    if (!options_.session_path.empty()) {
        if (!open_session(options_.session_path, options_.force))
            throw InvalidInputException(ui_.status);
        return;
    }
    std::string path = options_.mesh_path;
    if (path.empty()) {
#ifdef LAPEDIT_ASSET_DIR
        path = std::string(LAPEDIT_ASSET_DIR) + "/meshes/bar.off";
        if (!fs::exists(path))
            path.clear();
#endif
    }
    if (path.empty()) {
        // No file at all: a generated bar, so the editor always starts on something.
        auto opened = std::make_unique<Opened>();
        opened->editor = std::make_unique<Editor>(bar(24), options_.settings);
        install(std::move(opened), "", "", UnsavedEdits::Keep);
    } else if (!open_mesh(path)) {
        throw InvalidInputException(ui_.status);
    }
}

void EditorApp::offer_recovery() {
    std::string error;
    for (RecoveryCandidate& c : find_recoverable(state_dir_, &error)) {
        if (c.damaged()) {
            ui_.status = "recovery file " + c.session_file.string() + " is damaged: " + c.error;
        } else {
            recovery_offers_.push_back(std::move(c));
        }
    }
}

std::string EditorApp::recovery_offer() const {
    if (recovery_offers_.empty())
        return "";
    const RecoveryCandidate& c = recovery_offers_.front();
    return "Unsaved edits from an editor that did not close: " + std::to_string(c.command_count) +
           " commands on " + c.mesh_path +
           (c.document_path.empty() ? "" : " (session " + c.document_path + ")");
}

void EditorApp::restore_recovery(bool accept) {
    if (recovery_offers_.empty())
        return;
    const RecoveryCandidate c = recovery_offers_.front();
    if (accept) {
        // Not forced: the recovery file holds the mesh's SHA-256, and edits restored onto a
        // mesh file that changed since would not be the edits that were made.
        if (!open_session(c.session_file.string(), false))
            return;  // the offer stays, with the reason in the status line
        // The restored edits are unsaved until the person saves them.
        session_path_ = c.document_path;
        saved_revision_ = ~0ull;
        // The recovery file is internal (install leaves it out of Recent files); the session
        // the person was editing is what they would open again.
        if (!c.document_path.empty())
            add_recent(c.document_path);
        ui_.status = "restored " + std::to_string(c.command_count) + " commands";
        if (recovery_) {
            // Written under this editor's name before the old file goes: a crash now loses
            // nothing.
            recovery_->note_change(revision());
            save_recovery(RecoveryStore::Clock::now());
        }
    }
    if (const std::string error = remove_candidate(c); !error.empty())
        ui_.status = error;
    recovery_offers_.erase(recovery_offers_.begin());
}

void EditorApp::autosave() {
    if (!recovery_ || mesh_path_.empty())
        return;
    recovery_->note_change(revision());
    const auto now = RecoveryStore::Clock::now();
    if (unsaved() && recovery_->due(now)) {
        if (const std::string error = save_recovery(now); !error.empty()) {
            ui_.status = "autosave failed: " + error;
        }
    }
}

std::string EditorApp::save_recovery(RecoveryStore::Clock::time_point now) {
    // The session file this document belongs to goes with every write, so that a restored
    // document saves back to it (also when it was opened, not saved, in this editor).
    std::error_code ec;
    recovery_->set_document_path(session_path_.empty() ? ""
                                                       : fs::absolute(session_path_, ec).string());
    return recovery_->save(record_session(*editor_, mesh_reference("")), now);
}

MeshReference EditorApp::mesh_reference(const std::string& session_path) const {
    MeshReference ref;
    std::error_code ec;
    ref.path = mesh_path_.empty() ? "" : fs::absolute(mesh_path_, ec).string();
    if (!mesh_path_.empty() && !session_path.empty()) {
        // Relative to the session's folder, so a project folder can move as a whole.
        const fs::path rel =
            fs::relative(fs::absolute(mesh_path_), fs::absolute(session_path).parent_path(), ec);
        if (!ec && !rel.empty())
            ref.path = rel.string();
    }
    ref.vertices = editor_->rest().num_vertices();
    ref.faces = editor_->rest().num_faces();
    ref.sha256 = mesh_sha256_;
    return ref;
}

std::string EditorApp::install(std::unique_ptr<Opened> opened, const std::string& mesh_path,
                               const std::string& session_path, UnsavedEdits edits) {
    // Whatever can fail comes before anything is replaced: a failed open leaves the document,
    // its unsaved edits and their recovery file as they were.
    Picker picker(opened->editor->rest());
    const double diagonal = bounding_box_diagonal(opened->editor->rest().positions());
    std::unique_ptr<RecoveryStore> next_store;
    if (recovery_ && unsaved() && edits == UnsavedEdits::Keep && !mesh_path_.empty()) {
        // Edits replaced without a Discard (a caller of this API, a restore) stay on disk for
        // the next start, as after a crash; a store of its own serves the new document.
        next_store = std::make_unique<RecoveryStore>(state_dir_);
        recovery_->note_change(revision());
        if (const std::string error = save_recovery(RecoveryStore::Clock::now()); !error.empty())
            throw IOException("the unsaved edits could not be kept: " + error);
    }
    std::unique_ptr<DocumentScene> scene;
    try {
        scene = std::make_unique<DocumentScene>(*opened->editor, *renderer_);
    } catch (...) {
        // The renderer may be bound to the new mesh already: bind it back.
        if (editor_)
            scene_ = std::make_unique<DocumentScene>(*editor_, *renderer_);
        throw;
    }

    // Nothing below throws.
    std::string problem;
    if (next_store) {
        recovery_ = std::move(next_store);  // the old store releases its lock, keeps its file
    } else if (recovery_) {
        // Nothing unsaved, or the person discarded it: no offer of the old document is left.
        problem = recovery_->discard();
    }
    // The old scene refers to the old editor: it goes first.
    scene_ = std::move(scene);
    editor_ = std::move(opened->editor);
    mesh_sha256_ = opened->sha256;
    vertex_colors_ = std::move(opened->vertex_colors);
    if (vertex_colors_.rows() == editor_->rest().num_vertices() && vertex_colors_.rows() > 0)
        renderer_->set_vertex_colors(vertex_colors_);
    mesh_path_ = mesh_path;
    session_path_ = session_path;
    picker_ = std::move(picker);
    picker_positions_.reset();
    picker_fresh_ = true;
    bbox_diagonal_ = diagonal;
    ui_.camera_initialized = false;
    ui_.uv_camera_initialized = false;
    ui_.selected_vertex = -1;
    ui_.tools.drag = {};
    ++generation_;
    saved_revision_ = revision();
    status_is_error_ = false;  // an open that went through: an earlier failure is old
    if (!mesh_path.empty())
        add_recent(session_path.empty() ? mesh_path : session_path);
    return problem;
}

bool EditorApp::open_mesh(const std::string& path, UnsavedEdits edits) {
    try {
        auto opened = std::make_unique<Opened>();
        ReadAttributes attributes;
        Mesh mesh = read_mesh(path, attributes);
        opened->sha256 = sha256_file(path);
        opened->vertex_colors = std::move(attributes.colors);
        opened->editor = std::make_unique<Editor>(std::move(mesh), options_.settings);
        const int nv = opened->editor->rest().num_vertices();
        const std::string problem = install(std::move(opened), path, "", edits);
        std::string note;
        for (const std::string& n : mesh_notes(editor_->rest()))
            note += (note.empty() ? "" : "; ") + n;
        ui_.status = "opened " + path + " (" + std::to_string(nv) + " vertices" +
                     (note.empty() ? "" : "; " + note) + ")" +
                     (problem.empty() ? "" : "; " + problem);
        return true;
    } catch (const std::exception& e) {
        ui_.status = std::string("could not open mesh: ") + e.what();
        status_is_error_ = true;  // the next command that goes through clears it
        forget_recent_if_gone(path);
        return false;
    }
}

bool EditorApp::open_session(const std::string& path, bool force, UnsavedEdits edits) {
    try {
        const Session session = load_session(path);
        const std::string mesh_path = resolve_mesh_path(session, path);
        ReadAttributes attributes;
        Mesh mesh = read_mesh(mesh_path, attributes);
        check_session_mesh(session, mesh, mesh_path, force);
        validate_session_commands(session, mesh);
        auto opened = std::make_unique<Opened>();
        opened->sha256 = sha256_file(mesh_path);
        opened->vertex_colors = std::move(attributes.colors);
        std::optional<CameraState> camera;
        if (session.has_camera)
            camera = session.camera;
        opened->editor = std::make_unique<Editor>(std::move(mesh), session.settings, camera);
        // As `lapedit replay` does: each command runs to completion, so iterative methods
        // start where the recording did, and every command is an undo step.
        for (size_t i = 0; i < session.commands.size(); ++i) {
            opened->editor->execute(session.commands[i]);
            opened->editor->finish();
            if (const std::string error = opened->editor->take_error(); !error.empty()) {
                throw SolverException("command " + std::to_string(i) + ": " + error);
            }
        }
        opened->editor->take_screenshot_requests();  // the session's marks are not re-shot
        const std::string problem = install(std::move(opened), mesh_path, path, edits);
        ui_.status = "opened session " + path + " (" + std::to_string(session.commands.size()) +
                     " commands)" + (problem.empty() ? "" : "; " + problem);
        return true;
    } catch (const std::exception& e) {
        ui_.status = std::string("could not open session: ") + e.what();
        status_is_error_ = true;
        forget_recent_if_gone(path);
        return false;
    }
}

bool EditorApp::save_session(const std::string& path) {
    try {
        if (mesh_path_.empty())
            throw InvalidInputException("the generated mesh has no file: save the mesh first");
        record_camera();
        lapedit::save_session(record_session(*editor_, mesh_reference(path)), path);
        session_path_ = path;
        saved_revision_ = revision();
        if (recovery_) {
            recovery_->set_document_path(fs::absolute(path).string());
            recovery_->mark_saved(revision());
        }
        add_recent(path);
        ui_.status = "saved session " + path;
        return true;
    } catch (const std::exception& e) {
        ui_.status = std::string("could not save session: ") + e.what();
        return false;
    }
}

bool EditorApp::save_mesh(const std::string& path) {
    try {
        Mesh m = editor_->rest();
        m.set_positions(editor_->display_positions());
        // What the view shows, as far as the format holds it: OBJ and PLY get the shading
        // normals, PLY the shown field's colours (STL and OFF only the surface).
        const auto shown_normals = editor_->display_normals_shared();
        const MatrixXd normals = shown_normals ? *shown_normals : vertex_normals(m);
        // The shown field's colours, else the colours the mesh file came with (kept on export).
        const MatrixXd colors = shown_field_colors(editor_->document());
        MeshAttributes attributes{.normals = &normals};
        if (colors.rows() == m.num_vertices())
            attributes.colors = &colors;
        else if (vertex_colors_.rows() == m.num_vertices())
            attributes.colors = &vertex_colors_;
        write_mesh(m, path, attributes);
        ui_.status = "wrote " + path;
        if (const std::string note = write_mesh_note(m, path); !note.empty())
            ui_.status += " (" + note + ")";
        return true;
    } catch (const std::exception& e) {
        ui_.status = std::string("could not save mesh: ") + e.what();
        return false;
    }
}

void EditorApp::load_recent() {
    const nlohmann::json j = read_state_file(state_dir_ / "recent.json");
    if (j.is_discarded())
        return;
    try {
        for (const auto& p : j.at("files"))
            ui_.recent_files.push_back(p.get<std::string>());
    } catch (const std::exception&) {
        ui_.recent_files.clear();  // a damaged list is not worth an error: start a new one
    }
    ui::prune_recent_files(ui_.recent_files);
}

void EditorApp::add_recent(const std::string& path) {
    std::error_code ec;
    ui::add_recent_file(ui_.recent_files, fs::absolute(path, ec).lexically_normal().string(),
                        kMaxRecentFiles);
    write_recent();
}

void EditorApp::forget_recent_if_gone(const std::string& path) {
    std::error_code ec;
    const std::string absolute = fs::absolute(path, ec).lexically_normal().string();
    if (std::find(ui_.recent_files.begin(), ui_.recent_files.end(), absolute) ==
            ui_.recent_files.end() ||
        fs::is_regular_file(absolute, ec))
        return;
    std::erase(ui_.recent_files, absolute);
    write_recent();
}

void EditorApp::write_recent() {
    write_state_file(state_dir_, "recent.json", {{"files", ui_.recent_files}});
}

void EditorApp::load_preferences() {
    const nlohmann::json j = read_state_file(state_dir_ / "preferences.json");
    if (j.is_object() && j.contains("panel_width") && j["panel_width"].is_number()) {
        const double w = j["panel_width"].get<double>();
        if (std::isfinite(w))
            ui_.panel_width =
                std::clamp(static_cast<float>(w), ui::kSidePanelMinWidth, ui::kSidePanelMaxWidth);
    }
    saved_panel_width_ = ui_.panel_width;
}

void EditorApp::save_preferences() {
    saved_panel_width_ = ui_.panel_width;
    write_state_file(state_dir_, "preferences.json", {{"panel_width", ui_.panel_width}});
}

}  // namespace lapedit
