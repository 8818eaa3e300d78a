#include "engine/edit/editor.h"

#include <condition_variable>
#include <functional>
#include <mutex>
#include <thread>

#include "engine/edit/deformers.h"
#include "engine/edit/jobs.h"
#include "engine/geometry/exceptions.h"
#include "engine/geometry/normals.h"

namespace lapedit {

//! One worker thread running jobs in order (membranes, parameterizations, fields).
class JobRunner {
public:
    using Job = std::function<JobOutput()>;
    JobRunner() : worker_([this] { run(); }) {}
    ~JobRunner() {
        {
            std::lock_guard lock(mutex_);
            stop_ = true;
        }
        wake_.notify_all();
        worker_.join();
    }
    uint64_t post(Job job) {
        std::lock_guard lock(mutex_);
        const uint64_t seq = ++next_;
        queue_.emplace_back(seq, std::move(job));
        wake_.notify_all();
        return seq;
    }
    std::vector<JobOutput> take() {
        std::lock_guard lock(mutex_);
        return std::exchange(done_, {});
    }
    void wait_idle() {
        std::unique_lock lock(mutex_);
        idle_.wait(lock, [&] { return queue_.empty() && !running_; });
    }

private:
    void run() {
        for (;;) {
            std::pair<uint64_t, Job> item;
            {
                std::unique_lock lock(mutex_);
                wake_.wait(lock, [&] { return stop_ || !queue_.empty(); });
                if (stop_) {
                    return;
                }
                item = std::move(queue_.front());
                queue_.pop_front();
                running_ = true;
            }
            JobOutput out;
            try {
                out = item.second();
            } catch (const std::exception& e) {
                out.error = e.what();
            }
            out.seq = item.first;
            {
                std::lock_guard lock(mutex_);
                done_.push_back(std::move(out));
                running_ = false;
            }
            idle_.notify_all();
        }
    }

    std::mutex mutex_;
    std::condition_variable wake_, idle_;
    std::deque<std::pair<uint64_t, Job>> queue_;
    std::vector<JobOutput> done_;
    uint64_t next_ = 0;
    bool running_ = false, stop_ = false;
    std::thread worker_;
};

Editor::Editor(Mesh rest, DeformSettings settings, std::optional<CameraState> camera)
    : rest_(std::make_shared<const Mesh>(std::move(rest))),
      initial_settings_(settings),
      initial_camera_(camera),
      solver_(make_deformer_factory(rest_),
              [rest = rest_](const MatrixXd& V) {
                  Mesh m = *rest;
                  m.set_positions(V);
                  return vertex_normals(m);
              }),
      jobs_(std::make_unique<JobRunner>()) {
    present_.doc.deform = settings;
    if (camera)
        present_.doc.camera = *camera;
}

Editor::~Editor() = default;

void Editor::execute(const Command& command) {
    Entry next = present_;
    const CommandEffects effects = apply_command(*rest_, command, next.doc);
    next.command = command;
    undo_.push_back(std::move(present_));
    redo_.clear();
    present_ = std::move(next);
    ++revision_;
    start_work(command, effects);
}

void Editor::start_work(const Command& command, const CommandEffects& effects) {
    Document& doc = present_.doc;
    if (effects.reset_positions) {
        preview_.reset();
        preview_normals_.reset();
        present_.solve_seq = present_.job_seq = 0;  // pending results belong to the old pose
    }
    if (effects.solve && !doc.anchors.empty()) {
        auto initial =
            doc.positions ? doc.positions : std::make_shared<const MatrixXd>(rest_->positions());
        // If the previous state's solve is still running, start from its result, as a replay
        // (which waits for every command) would: iterative methods then agree exactly.
        const uint64_t previous = present_.solve_seq;
        present_.solve_seq = solver_.post_commit(structure_key(doc), anchor_targets(doc),
                                                 make_solve_values(doc.deform), initial, previous);
        last_posted_ = present_.solve_seq;
    }
    if (effects.membrane) {
        present_.job_seq =
            jobs_->post([rest = rest_, doc, command] { return membrane_job(*rest, doc, command); });
    }
    if (effects.parameterize) {
        present_.job_seq = jobs_->post(
            [rest = rest_, doc, command] { return parameterize_job(*rest, doc, command); });
    }
    if (effects.field)
        post_field();
    if (effects.screenshot)
        screenshots_.push_back(command);
}

void Editor::post_field() {
    present_.field_seq =
        jobs_->post([rest = rest_, doc = present_.doc] { return field_job(*rest, doc); });
}

bool Editor::undo() {
    if (undo_.empty())
        return false;
    redo_.push_back(std::move(present_));
    present_ = std::move(undo_.back());
    undo_.pop_back();
    preview_.reset();
    preview_normals_.reset();
    ++revision_;
    return true;
}

bool Editor::redo() {
    if (redo_.empty())
        return false;
    undo_.push_back(std::move(present_));
    present_ = std::move(redo_.back());
    redo_.pop_back();
    preview_.reset();
    preview_normals_.reset();
    ++revision_;
    return true;
}

void Editor::preview_move(int vertex, const Vector3d& target) {
    Document doc = present_.doc;
    const int i = doc.find_anchor(vertex);
    if (i < 0)
        return;
    doc.anchors[i].target = target;
    preview_seq_ =
        solver_.post(structure_key(doc), anchor_targets(doc), make_solve_values(doc.deform));
}

std::vector<Editor::Entry*> Editor::pending_entries(uint64_t Entry::*member, uint64_t seq) {
    // A command executed while work was pending copies its seq: every copy gets the result.
    std::vector<Entry*> found;
    if (present_.*member == seq)
        found.push_back(&present_);
    for (auto* stack : {&undo_, &redo_}) {
        for (Entry& e : *stack) {
            if (e.*member == seq)
                found.push_back(&e);
        }
    }
    return found;
}

bool Editor::poll() {
    bool changed = false;
    for (const auto& r : solver_.take_commits()) {
        last_prepare_ms_ = r->prepare_ms;
        last_solve_ms_ = r->solve_ms;
        last_energies_ = r->energies;
        last_residual_ = r->residual;
        const std::vector<Entry*> entries = pending_entries(&Entry::solve_seq, r->seq);
        if (!r->error.empty() && !entries.empty())
            error_ = r->error;
        for (Entry* e : entries) {
            e->solve_seq = 0;
            if (!r->error.empty())
                continue;
            e->doc.positions = std::make_shared<const MatrixXd>(r->positions);
            e->doc.normals = std::make_shared<const MatrixXd>(r->normals);
            if (e == &present_) {
                changed = true;
                // The committed result replaces the drag preview that led to it.
                if (r->seq > preview_seq_) {
                    preview_.reset();
                    preview_normals_.reset();
                }
                // Every field depends on the positions (curvature, eigenvectors, the
                // cotangent weights of interpolation, distortion): recompute it.
                if (present_.doc.field.kind != FieldKind::None)
                    post_field();
            }
        }
    }
    if (auto p = solver_.take_newer(preview_seq_ ? preview_seq_ - 1 : ~0ull)) {
        // A preview older than the last commit is stale even if it finished later.
        if (!p->commit && p->seq == preview_seq_ && preview_seq_ > last_posted_ &&
            p->error.empty()) {
            preview_ = std::make_shared<const MatrixXd>(p->positions);
            preview_normals_ = std::make_shared<const MatrixXd>(p->normals);
            changed = true;
        }
    }
    for (JobOutput& out : jobs_->take()) {
        auto member = out.kind == JobOutput::Kind::Field ? &Entry::field_seq : &Entry::job_seq;
        const std::vector<Entry*> entries = pending_entries(member, out.seq);
        if (!out.error.empty() && !entries.empty())
            error_ = out.error;
        for (Entry* e : entries) {
            e->*member = 0;
            if (!out.error.empty())
                continue;
            Document& d = e->doc;
            if (out.kind == JobOutput::Kind::Positions) {
                d.positions = out.positions;
                d.normals = out.normals;
                d.membrane_fixed = out.fixed;
            } else if (out.kind == JobOutput::Kind::Parameterization) {
                d.uv = out.uv;
                d.uv_faces = out.uv_faces;
                d.distortion = out.distortion;
            } else {
                d.field_values = out.field;
                if (out.eigenvalues)
                    d.eigenvalues = out.eigenvalues;
            }
            changed |= e == &present_;
        }
    }
    return changed;
}

void Editor::finish() {
    // A solve result may post a field job, and a job may not post solves: two rounds suffice.
    for (int round = 0; round < 2; ++round) {
        if (last_posted_)
            solver_.wait(last_posted_);
        jobs_->wait_idle();
        poll();
    }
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

bool Editor::busy() const {
    const auto pending = [](const Entry& e) { return e.solve_seq || e.job_seq || e.field_seq; };
    if (pending(present_))
        return true;
    for (const auto* stack : {&undo_, &redo_}) {
        for (const Entry& e : *stack) {
            if (pending(e))
                return true;
        }
    }
    return false;
}

std::vector<Command> Editor::commands() const {
    std::vector<Command> list;
    for (const Entry& e : undo_) {
        if (!e.command.is_null())
            list.push_back(e.command);
    }
    if (!present_.command.is_null())
        list.push_back(present_.command);
    return list;
}

std::string Editor::take_error() {
    return std::exchange(error_, {});
}

std::vector<Command> Editor::take_screenshot_requests() {
    return std::exchange(screenshots_, {});
}

}  // namespace lapedit
