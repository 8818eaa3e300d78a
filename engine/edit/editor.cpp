#include "engine/edit/editor.h"

#include <condition_variable>
#include <functional>
#include <mutex>
#include <new>
#include <thread>

#include "engine/edit/command_names.h"
#include "engine/edit/deformers.h"
#include "engine/edit/groups.h"
#include "engine/edit/jobs/job_runner.h"
#include "engine/edit/jobs/jobs.h"
#include "engine/geometry/core/exceptions.h"
#include "engine/geometry/mesh/normals.h"

namespace lapedit {

namespace {

std::shared_ptr<const MatrixXd> positions_of(const std::shared_ptr<const SolveResult>& r) {
    return std::shared_ptr<const MatrixXd>(r, &r->positions);  // aliasing: no copy
}

std::shared_ptr<VertexNormalsData> vertex_normals_data(const Mesh& mesh) {
    auto data = std::make_shared<VertexNormalsData>();
    vertex_normals_precompute(mesh, *data);
    return data;
}

std::shared_ptr<const MatrixXd> normals_of(const std::shared_ptr<const SolveResult>& r) {
    return std::shared_ptr<const MatrixXd>(r, &r->normals);
}

//! What a recorded command holds beyond its struct (which sizeof(Entry) counts).
size_t heap_bytes(const Command& command) {
    return command_bytes(command) - sizeof(Command);
}

template <class T>
size_t vector_bytes(const std::vector<T>& v) {
    return v.capacity() * sizeof(T);
}

//! A command's job over `doc` at the pose the job starts from: run(rest, that document, command).
template <class C>
std::function<JobOutput(const Pose&, Progress*)> job_at_pose(
    std::shared_ptr<const Mesh> rest, Document doc, C command,
    JobOutput (*run)(const Mesh&, const Document&, const C&)) {
    return [rest = std::move(rest), doc = std::move(doc), command = std::move(command), run](
               const Pose& pose, Progress*) {
        Document d = doc;
        d.positions = pose.positions;
        return run(*rest, d, command);
    };
}

}  // namespace

Editor::Editor(Mesh rest, DeformSettings settings, std::optional<CameraState> camera,
               std::unique_ptr<SolverFactory> factory)
    : board_(std::make_shared<ProgressBoard>()),
      rest_(std::make_shared<const Mesh>(std::move(rest))),
      rest_positions_(rest_, &rest_->positions()),
      rest_poses_(std::make_shared<RestPoses>()),
      normals_data_(vertex_normals_data(*rest_)),
      initial_settings_(settings),
      initial_camera_(camera),
      solver_(factory ? std::move(factory) : make_deformer_factory(rest_, rest_poses_),
              [data = normals_data_](const MatrixXd& V) { return vertex_normals(*data, V); }),
      jobs_(std::make_unique<JobRunner>()) {
    present_.doc.deform = settings;
    if (camera)
        present_.doc.camera = *camera;
    account(present_, +1);
    solver_.open(structure_key(present_.doc));  // the first anchor's analysis, in the background
}

Editor::~Editor() = default;

void Editor::execute(const nlohmann::json& command) {
    execute(command_from_json(command));
}

void Editor::execute(const Command& command) {
    Entry next = present_;
    const CommandEffects effects = apply_command(*rest_, command, next.doc);
    next.id = ++next_id_;
    next.command = command;
    if (effects.group_start) {
        // Recorded, so a replay starts the group where this one started, whatever the
        // positions are when it runs.
        AffineRows rows(3);
        for (int r = 0; r < 3; ++r) {
            for (int k = 0; k < 4; ++k)
                rows[r][k] = (*effects.group_start)(r, k);
        }
        std::get<AddGroupCommand>(*next.command).matrix = std::move(rows);
        const Group& g = next.doc.groups.back();
        message_ = "group " + std::to_string(g.id) + " (" + g.name +
                   "): its rest is the rest pose; it starts at the affine map that fits the "
                   "shape shown, so the mesh stays where it is";
    }
    next.command_bytes = heap_bytes(*next.command);
    for (Entry& e : redo_)
        account(e, -1);
    redo_.clear();
    // The state before keeps only what this command changed of its lists.
    account(present_, -1);
    present_.edge = diff_lists(present_.doc, next.doc);
    strip_lists(present_.doc);
    account(present_, +1);
    undo_.push_back(std::move(present_));
    present_ = std::move(next);
    ++revision_;
    start_work(command, effects);
    account(present_, +1);
    enforce_budget();
}

void Editor::start_work(const Command& command, const CommandEffects& effects) {
    Document& doc = present_.doc;
    if (effects.reset_positions) {
        preview_.reset();
        preview_normals_.reset();
        preview_floor_ = std::max(preview_seq_, last_posted_);
        // Pending positions belong to the old pose; the rest pose has no problem of its own.
        present_.work[kPose].reset();
        present_.problem[int(ProblemKind::Deformation)].clear();
        present_.problem[int(ProblemKind::Membrane)].clear();
    }
    if (effects.rest_changed && doc.rest_positions)
        rest_poses_->add(doc.rest_id, doc.rest_positions);
    bool moves = false;
    if (effects.solve && doc.has_constraints()) {
        post_solve();
        moves = true;
    }
    if (effects.membrane) {
        post_job(kPose, ProblemKind::Membrane,
                 job_at_pose(rest_, doc, std::get<MembraneCommand>(command), membrane_job));
        moves = true;
    }
    if (effects.parameterize) {
        post_job(kUv, ProblemKind::Parameterization,
                 job_at_pose(rest_, doc, std::get<ParameterizeCommand>(command), parameterize_job));
    }
    // Every field depends on the positions (curvature, eigenvectors, the cotangent weights of
    // interpolation, distortion): new positions recompute it, after them.
    // The distortion field also depends on the uvs.
    if (effects.field || (moves && doc.field.kind != FieldKind::None) ||
        (effects.parameterize && doc.field.kind == FieldKind::Distortion)) {
        post_field();
    }
    if (effects.screenshot)
        screenshots_.push_back(std::get<ScreenshotCommand>(command));
}

std::shared_ptr<PoseFuture> Editor::pose_now() const {
    if (present_.work[kPose])
        return present_.work[kPose]->pose;
    return std::make_shared<PoseFuture>(Pose{present_.doc.positions, present_.doc.normals});
}

std::shared_ptr<Progress> Editor::work_progress_for_present() {
    auto progress = std::make_shared<WorkProgress>(board_);
    if (present_.command && failed_reason(*present_.command) == kCancelled) {
        progress->cancel();  // recorded cancelled: it is again, before it starts
    }
    // Forget the work that has ended (its Progress is gone) before holding another.
    std::erase_if(cancellable_, [](const std::weak_ptr<Progress>& p) { return p.expired(); });
    cancellable_.push_back(progress);
    return progress;
}

void Editor::cancel_work() {
    for (const std::weak_ptr<Progress>& p : cancellable_) {
        if (const std::shared_ptr<Progress> progress = p.lock())
            progress->cancel();
    }
    cancellable_.clear();
}

std::string Editor::work_progress() const {
    return board_->get();
}

void Editor::post_solve() {
    const Document& doc = present_.doc;
    auto work = std::make_shared<PendingWork>();
    work->slot = kPose;
    work->kind = int(ProblemKind::Deformation);
    work->origin = present_.id;
    const std::shared_ptr<PoseFuture> before = pose_now();
    work->pose = std::make_shared<PoseFuture>(before);
    SolveRequest request;
    request.structure_key = structure_key(doc);
    request.targets = anchor_targets(doc, document_rest(doc, *rest_));
    request.values = make_solve_values(doc.deform);
    request.progress = work_progress_for_present();
    // An iterative method starts where the state before this command is once its own work
    // has landed, as in a replay, which waits for every command.
    request.initial_source = [before, rest = rest_positions_] {
        const Pose p = before->get();
        return p.positions ? p.positions : rest;
    };
    auto guard = std::make_shared<PoseGuard>();  // (a temporary guard would fire at once)
    guard->future = work->pose;
    request.on_done = [guard](const std::shared_ptr<const SolveResult>& r) {
        if (r->error.empty())
            guard->future->finish(Pose{positions_of(r), normals_of(r)});
        else
            guard->future->finish(std::nullopt);
    };
    last_posted_ = solver_.post_commit(std::move(request));
    commit_work_[last_posted_] = work;
    present_.work[kPose] = std::move(work);
    ++outstanding_;
}

void Editor::post_job(Slot slot, ProblemKind kind,
                      std::function<JobOutput(const Pose&, Progress*)> job) {
    auto work = std::make_shared<PendingWork>();
    work->slot = slot;
    work->kind = int(kind);
    work->origin = present_.id;
    const std::shared_ptr<PoseFuture> before = pose_now();
    if (slot == kPose)
        work->pose = std::make_shared<PoseFuture>(before);
    jobs_->post(work, [before, job = std::move(job), progress = work_progress_for_present()] {
        const Pose pose = before->get();
        check_cancelled(progress.get());  // cancelled while it waited
        return job(pose, progress.get());
    });
    present_.work[slot] = std::move(work);
    ++outstanding_;
}

void Editor::post_field() {
    // Uvs still being computed: the field reads them when it runs (after that job).
    std::shared_ptr<const PendingWork> uv_work = present_.work[kUv];
    post_job(kField, ProblemKind::Field,
             [rest = rest_, doc = present_.doc, uv_work = std::move(uv_work),
              count = &field_computations_,
              budget = spectral_budget_](const Pose& pose, Progress* progress) {
                 Document d = doc;
                 d.positions = pose.positions;
                 if (uv_work && uv_work->uv) {
                     d.uv = uv_work->uv;
                     d.uv_faces = uv_work->uv_faces;
                 }
                 ++*count;
                 return field_job(*rest, d, budget, progress);
             });
}

void Editor::step_to(Entry& next, bool forward) {
    // Only the present state holds the lists: hand them to `next` and apply the delta between
    // the two (engine/edit/history_delta.h); the delta moves to the state left behind.
    account(present_, -1);
    account(next, -1);
    move_lists(present_.doc, next.doc);
    if (forward)
        apply_forward(next.edge, next.doc);
    else
        apply_backward(next.edge, next.doc);
    present_.edge = std::move(next.edge);
    next.edge = {};
    account(present_, +1);
    account(next, +1);
    preview_.reset();
    preview_normals_.reset();
    preview_floor_ = std::max(preview_seq_, last_posted_);
    ++revision_;
}

bool Editor::undo() {
    if (undo_.empty())
        return false;
    step_to(undo_.back(), false);
    redo_.push_back(std::move(present_));
    present_ = std::move(undo_.back());
    undo_.pop_back();
    return true;
}

bool Editor::redo() {
    if (redo_.empty())
        return false;
    step_to(redo_.back(), true);
    undo_.push_back(std::move(present_));
    present_ = std::move(redo_.back());
    redo_.pop_back();
    return true;
}

std::vector<std::string> Editor::history() const {
    const auto name = [](const Entry& e) {
        return e.command ? describe_command(*e.command) : std::string("Initial state");
    };
    std::vector<std::string> lines;
    lines.reserve(timeline_size());
    for (const Entry& e : undo_)
        lines.push_back(name(e));
    lines.push_back(name(present_));
    for (auto it = redo_.rbegin(); it != redo_.rend(); ++it)
        lines.push_back(name(*it));
    return lines;
}

std::string Editor::undo_name() const {
    return !undo_.empty() && present_.command ? describe_command(*present_.command) : "";
}

std::string Editor::redo_name() const {
    return !redo_.empty() && redo_.back().command ? describe_command(*redo_.back().command) : "";
}

void Editor::preview_move(int vertex, const Vector3d& target) {
    Document doc = present_.doc;
    const int i = doc.find_anchor(vertex);
    if (i < 0)
        return;
    doc.anchors[i].target = target;
    preview_seq_ = solver_.post(structure_key(doc), anchor_targets(doc, document_rest(doc, *rest_)),
                                make_solve_values(doc.deform));
}

void Editor::preview_moves(const std::vector<int>& vertices, const std::vector<Vector3d>& targets) {
    Document doc = present_.doc;
    bool any = false;
    for (size_t k = 0; k < vertices.size() && k < targets.size(); ++k) {
        const int i = doc.find_anchor(vertices[k]);
        if (i < 0 || !targets[k].allFinite())
            continue;
        doc.anchors[i].target = targets[k];
        any = true;
    }
    if (!any)
        return;
    preview_seq_ = solver_.post(structure_key(doc), anchor_targets(doc, document_rest(doc, *rest_)),
                                make_solve_values(doc.deform));
}

void Editor::preview_group(int group, const Affine34d& affine) {
    Document doc = present_.doc;
    const int i = doc.find_group(group);
    if (i < 0 || !affine.allFinite())
        return;
    doc.groups[i].affine = affine;
    preview_seq_ = solver_.post(structure_key(doc), anchor_targets(doc, document_rest(doc, *rest_)),
                                make_solve_values(doc.deform));
}

void Editor::cancel_preview() {
    preview_.reset();
    preview_normals_.reset();
    preview_floor_ = std::max(preview_floor_, preview_seq_);
}

Editor::Entry& Editor::at(size_t i) {
    if (i < undo_.size())
        return undo_[i];
    if (i == undo_.size())
        return present_;
    return redo_[redo_.size() - 1 - (i - undo_.size() - 1)];
}

bool Editor::find_index(uint64_t id, size_t& index) {
    size_t lo = 0, hi = timeline_size();
    while (lo < hi) {
        const size_t mid = lo + (hi - lo) / 2;
        if (at(mid).id < id)
            lo = mid + 1;
        else
            hi = mid;
    }
    index = lo;
    return lo < timeline_size() && at(lo).id == id;
}

bool Editor::land(const PendingWork& work, const std::string& error,
                  const std::function<void(Document&)>& apply) {
    --outstanding_;
    // The states waiting for this work are its origin and the ones made from it while it ran:
    // a contiguous run of the timeline (ids increase along it), then the states waiting for
    // later work of the same slot, until one has nothing pending there.
    size_t i = 0;
    if (!find_index(work.origin, i))
        return false;  // the origin was undone and replaced: nobody waits any more
    bool changed = false;
    for (; i < timeline_size(); ++i) {
        Entry& e = at(i);
        const PendingWork* held = e.work[work.slot].get();
        if (held != &work) {
            // A later state waiting for later work of this slot was copied before this result
            // arrived: it shows this one until its own lands (and keeps it if that fails), and
            // has its problem, as it would have had it when made after the result (a replay).
            // A state with nothing pending here has a newer result, or reset it: stop.
            if (!held)
                break;
            account(e, -1);
            if (error.empty()) {
                apply(e.doc);
                e.problem[work.kind].clear();
            } else {
                e.problem[work.kind] = error;
            }
            account(e, +1);
            changed |= &e == &present_;
            continue;
        }
        account(e, -1);
        e.work[work.slot].reset();
        if (error.empty()) {
            apply(e.doc);
            e.problem[work.kind].clear();  // only this kind's success clears its problem
        } else {
            e.problem[work.kind] = error;
            // The command is recorded with its failure, so its session reopens to this state.
            // A failure it came with (a replayed session) was expected: not an error.
            if (e.id == work.origin && e.command && !failed_reason(*e.command)) {
                failed_reason(*e.command) = error;
                e.command_bytes = heap_bytes(*e.command);
                error_ = error;
            }
        }
        account(e, +1);
        changed |= &e == &present_;
    }
    return changed;
}

bool Editor::poll() {
    bool changed = false;
    for (const auto& r : solver_.take_commits()) {
        last_prepare_ms_ = r->prepare_ms;
        last_solve_ms_ = r->solve_ms;
        last_energies_ = r->energies;
        last_residual_ = r->residual;
        last_path_ = r->path;
        last_structure_ = r->structure;
        const auto it = commit_work_.find(r->seq);
        if (it == commit_work_.end())
            continue;
        const std::shared_ptr<PendingWork> work = std::move(it->second);
        commit_work_.erase(it);
        const bool here = land(*work, r->error, [&](Document& d) {
            d.positions = positions_of(r);
            d.normals = normals_of(r);
        });
        if (here) {
            changed = true;
            // The committed result replaces the drag preview that led to it.
            if (r->seq > preview_seq_) {
                preview_.reset();
                preview_normals_.reset();
            }
        }
    }
    // The newest *finished* preview, even if newer ones were posted since: a slow solver then
    // still shows the drag. Not one older than the last commit, an undo or a reset.
    if (auto p = solver_.take_newer(std::max(shown_preview_seq_, preview_floor_))) {
        if (!p->commit && p->error.empty() && p->seq > last_posted_ &&
            preview_seq_ > last_posted_) {
            preview_ = positions_of(p);
            preview_normals_ = normals_of(p);
            shown_preview_seq_ = p->seq;
            changed = true;
        }
    }
    for (JobOutput& out : jobs_->take()) {
        const std::shared_ptr<PendingWork> work = out.work;
        changed |= land(*work, out.error, [&](Document& d) {
            if (out.kind == JobOutput::Kind::Positions) {
                d.positions = out.positions;
                d.normals = out.normals;
                d.membrane_fixed = out.fixed;  // shared: every waiting state holds the same
            } else if (out.kind == JobOutput::Kind::Parameterization) {
                d.uv = out.uv;
                d.uv_faces = out.uv_faces;
                d.distortion = out.distortion;
            } else {
                d.field_values = out.field;
                if (out.eigenvalues)
                    d.eigenvalues = out.eigenvalues;
            }
        });
    }
    enforce_budget();
    if (!busy())
        board_->set({});  // nothing runs: no report of it stays on the progress line
    return changed;
}

void Editor::finish() {
    // Work chains on earlier work on the worker threads, so the last solve and an idle job
    // thread mean everything posted has ended; a second round only if a result came late.
    for (int round = 0; round < 2 && busy(); ++round) {
        if (last_posted_)
            solver_.wait(last_posted_);
        jobs_->wait_idle();
        poll();
    }
}

void Editor::wait_preview() {
    if (preview_seq_)
        solver_.wait(preview_seq_);
    poll();
}

const MatrixXd& Editor::display_positions() const {
    if (preview_)
        return *preview_;
    return present_.doc.positions ? *present_.doc.positions : rest_->positions();
}

std::shared_ptr<const MatrixXd> Editor::display_positions_shared() const {
    return preview_ ? preview_ : present_.doc.positions;
}

std::shared_ptr<const MatrixXd> Editor::display_normals_shared() const {
    return preview_ ? preview_normals_ : present_.doc.normals;
}

std::vector<CommandJson> Editor::commands() const {
    std::vector<CommandJson> list = dropped_commands_.to_vector();
    for (const Entry& e : undo_) {
        if (e.command)
            list.push_back(command_to_json(*e.command));
    }
    if (present_.command)
        list.push_back(command_to_json(*present_.command));
    return list;
}

std::string Editor::take_error() {
    return std::exchange(error_, {});
}

std::string Editor::problem(ProblemKind kind) const {
    return present_.problem[int(kind)];
}

std::string Editor::problem() const {
    for (const std::string& p : present_.problem) {
        if (!p.empty())
            return p;
    }
    return "";
}

std::string Editor::take_message() {
    return std::exchange(message_, {});
}

std::vector<ScreenshotCommand> Editor::take_screenshot_requests() {
    return std::exchange(screenshots_, {});
}

void Editor::set_history_budget(size_t bytes) {
    history_budget_ = bytes;
    enforce_budget();
}

void Editor::account(const Entry& e, int sign) {
    const Document& d = e.doc;
    size_t group_bytes = vector_bytes(d.groups);
    for (const Group& g : d.groups)
        group_bytes += vector_bytes(g.vertices) + g.name.capacity();
    size_t problem_bytes = 0;
    for (const std::string& p : e.problem)
        problem_bytes += p.size();
    const size_t own = sizeof(Entry) + e.command_bytes + vector_bytes(d.anchors) + group_bytes +
                       vector_bytes(d.selection) + vector_bytes(d.roi) + e.edge.bytes() +
                       d.rest_id.size() + problem_bytes;
    history_bytes_ = sign > 0 ? history_bytes_ + own : history_bytes_ - own;
    // Arrays shared between states (positions, fields, uvs) count once, however many states
    // hold them: an undo step that did not change them costs a pointer.
    const auto shared = [&](const void* p, size_t bytes) {
        if (!p)
            return;
        if (sign > 0) {
            SharedArray& a = shared_[p];
            if (a.refs++ == 0) {
                a.bytes = bytes;
                history_bytes_ += bytes;
            }
        } else {
            const auto it = shared_.find(p);
            if (it != shared_.end() && --it->second.refs == 0) {
                history_bytes_ -= it->second.bytes;
                shared_.erase(it);
            }
        }
    };
    const auto matrix = [&](const auto& m) {
        if (m)
            shared(m.get(), sizeof(*m) + sizeof(typename std::decay_t<decltype(*m)>::Scalar) *
                                             static_cast<size_t>(m->size()));
    };
    matrix(d.positions);
    matrix(d.normals);
    matrix(d.rest_positions);
    matrix(d.rest_normals);
    matrix(d.uv);
    matrix(d.uv_faces);
    matrix(d.function_values);
    matrix(d.field_values);
    matrix(d.eigenvalues);
    if (d.membrane_fixed)
        shared(d.membrane_fixed.get(), sizeof(*d.membrane_fixed) + vector_bytes(*d.membrane_fixed));
    if (d.distortion) {
        const DistortionReport& r = *d.distortion;
        // face ids, flipped faces and the per-face values: about five numbers per face
        shared(d.distortion.get(), sizeof(r) + vector_bytes(r.face_ids) +
                                       vector_bytes(r.flipped_faces) +
                                       4 * sizeof(double) * r.face_ids.size());
    }
}

void Editor::enforce_budget() {
    size_t dropped = 0;
    // Oldest first; a step still waiting for work stays (its result, or its failure, must
    // reach its command).
    while (history_bytes_ > history_budget_ && !undo_.empty()) {
        Entry& oldest = undo_.front();
        if (oldest.work[kPose] || oldest.work[kUv] || oldest.work[kField])
            break;
        account(oldest, -1);
        if (oldest.command)
            dropped_commands_.push_back(command_to_json(*oldest.command));
        undo_.pop_front();
        ++dropped;
    }
    if (dropped) {
        message_ = "undo history over its " + std::to_string(history_budget_ >> 20) +
                   " MB budget: the oldest " + std::to_string(dropped) +
                   (dropped == 1 ? " step was" : " steps were") +
                   " dropped (they stay in the session)";
    }
}

}  // namespace lapedit
