// Autosave and crash recovery: the timing of autosaves, which files a new editor is offered,
// damaged and unwritable files, and that a recovered session replays to the crashed editor's
// positions. A "crash" is a RecoveryStore destroyed without discard(): the kernel releases a
// dead process's lock in the same way.
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "engine/edit/editor.h"
#include "engine/edit/persistence/recovery.h"
#include "engine/edit/persistence/session.h"
#include "engine/edit/persistence/sha256.h"
#include "engine/geometry/deform/laplacian_editing.h"
#include "engine/geometry/io/io.h"
#include "engine/geometry/mesh/shapes.h"
#include "tests/unit/support.h"

using namespace lapedit;
using namespace std::chrono_literals;
using nlohmann::json;
namespace fs = std::filesystem;
using Clock = RecoveryStore::Clock;

namespace {

// An arbitrary steady-clock instant: the store only compares differences.
const Clock::time_point t0 = Clock::time_point{} + 1000h;

Session session_with(std::size_t commands) {
    Session s;
    s.mesh = {"/meshes/ball.off", 42, 80, ""};
    for (std::size_t i = 0; i < commands; ++i)
        s.commands.push_back({{"type", "add_anchor"}, {"vertex", i}, {"kind", "fixed"}});
    return s;
}

std::string recovery_read_file(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
}

std::vector<std::string> files_in(const fs::path& dir) {
    std::vector<std::string> names;
    for (const auto& entry : fs::directory_iterator(dir))
        names.push_back(entry.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
}

// The pid of a child that has exited and been reaped: no process has it (until the kernel
// reuses it, which takes a full turn of the pid space).
int dead_pid() {
    const pid_t child = ::fork();
    if (child == 0)
        ::_exit(0);
    int status = 0;
    ::waitpid(child, &status, 0);
    return static_cast<int>(child);
}

// Leaves the files of an editor that crashed after one autosave.
void crash_after_save(const fs::path& dir, const Session& session, ProcessIdentity owner) {
    RecoveryStore store(dir, 3s, std::move(owner));
    store.note_change(1);
    ASSERT_EQ(store.save(session, t0), "");
}

json recovery_point(const Vector3d& p) {
    return {p.x(), p.y(), p.z()};
}

}  // namespace

TEST(Recovery, the_default_folder_follows_the_environment) {
    const auto saved = [](const char* name) {
        const char* value = std::getenv(name);
        return value ? std::optional<std::string>(value) : std::nullopt;
    };
    const auto state = saved("LAPEDIT_STATE_DIR"), xdg = saved("XDG_STATE_HOME"),
               home = saved("HOME");
    ::setenv("LAPEDIT_STATE_DIR", "/a/state", 1);
    ::setenv("XDG_STATE_HOME", "/x/state", 1);
    ::setenv("HOME", "/h/me", 1);
    EXPECT_EQ(default_recovery_dir(), fs::path("/a/state"));
    ::unsetenv("LAPEDIT_STATE_DIR");
    EXPECT_EQ(default_recovery_dir(), fs::path("/x/state/lapedit"));
    ::setenv("XDG_STATE_HOME", "relative/state", 1);  // the XDG spec says to ignore it
    EXPECT_EQ(default_recovery_dir(), fs::path("/h/me/.local/state/lapedit"));
    ::unsetenv("XDG_STATE_HOME");
    EXPECT_EQ(default_recovery_dir(), fs::path("/h/me/.local/state/lapedit"));
    ::unsetenv("HOME");
    const fs::path temp = default_recovery_dir();
    EXPECT_EQ(temp.filename(), "lapedit-state-" + std::to_string(::getuid()));
    EXPECT_TRUE(temp.is_absolute());
    const auto restore = [](const char* name, const std::optional<std::string>& value) {
        if (value)
            ::setenv(name, value->c_str(), 1);
        else
            ::unsetenv(name);
    };
    restore("LAPEDIT_STATE_DIR", state);
    restore("XDG_STATE_HOME", xdg);
    restore("HOME", home);
}

TEST(Recovery, autosaves_come_at_most_once_per_interval_while_there_are_unsaved_edits) {
    const std::string dir = test::temp_dir();
    RecoveryStore store(dir, 3s);
    EXPECT_FALSE(store.due(t0)) << "nothing edited yet";
    store.note_change(1);
    EXPECT_TRUE(store.due(t0)) << "the first edit after a quiet time is saved at once";
    ASSERT_EQ(store.save(session_with(1), t0), "");
    EXPECT_TRUE(fs::exists(store.session_file()));
    EXPECT_FALSE(store.due(t0 + 1h)) << "nothing new since the autosave";

    store.note_change(2);
    EXPECT_FALSE(store.due(t0 + 2999ms));
    EXPECT_TRUE(store.due(t0 + 3s));
    store.note_change(3);  // a burst: one write covers both
    ASSERT_EQ(store.save(session_with(3), t0 + 3500ms), "");
    store.note_change(4);
    EXPECT_FALSE(store.due(t0 + 6499ms));
    EXPECT_TRUE(store.due(t0 + 6500ms));

    // Saved by the person: nothing to autosave, however long it waits.
    store.note_change(5);
    EXPECT_EQ(store.mark_saved(5), "");
    EXPECT_FALSE(store.dirty());
    EXPECT_FALSE(store.due(t0 + 1h));

    RecoveryStore quick(dir, 250ms);
    quick.note_change(7);
    ASSERT_EQ(quick.save(session_with(1), t0), "");
    quick.note_change(8);
    EXPECT_FALSE(quick.due(t0 + 249ms));
    EXPECT_TRUE(quick.due(t0 + 250ms));
    EXPECT_EQ(quick.discard(), "");
    EXPECT_EQ(store.discard(), "");
}

TEST(Recovery, a_crashed_editors_file_is_offered_with_what_it_holds) {
    const std::string dir = test::temp_dir();
    const auto before = std::chrono::system_clock::now();
    {
        RecoveryStore store(dir);
        store.set_document_path("/home/me/bent.json");
        store.note_change(1);
        ASSERT_EQ(store.save(session_with(3), t0), "");
        EXPECT_TRUE(find_recoverable(dir).empty()) << "its editor is still running";
    }  // destroyed without discard(): a crash
    const auto after = std::chrono::system_clock::now();
    const auto unix_ms = [](auto t) {
        return std::chrono::duration_cast<std::chrono::milliseconds>(t.time_since_epoch()).count();
    };

    std::string error = "untouched";
    const auto found = find_recoverable(dir, &error);
    EXPECT_EQ(error, "");
    ASSERT_EQ(found.size(), 1u);
    const RecoveryCandidate& c = found[0];
    EXPECT_FALSE(c.damaged()) << c.error;
    EXPECT_EQ(c.pid, ::getpid());
    EXPECT_EQ(c.mesh_path, "/meshes/ball.off");
    EXPECT_EQ(c.command_count, 3u);
    EXPECT_EQ(c.document_path, "/home/me/bent.json");
    // File times have the file system's granularity: allow a few milliseconds.
    EXPECT_GE(c.saved_unix_ms, unix_ms(before) - 20);
    EXPECT_LE(c.saved_unix_ms, unix_ms(after) + 20);
    EXPECT_GE(c.started_unix_ms, unix_ms(before) - 1);
    EXPECT_LE(c.started_unix_ms, c.saved_unix_ms + 20);
    EXPECT_EQ(load_session(c.session_file.string()).commands, session_with(3).commands);

    EXPECT_EQ(remove_candidate(c), "");
    EXPECT_TRUE(find_recoverable(dir).empty());
    EXPECT_TRUE(files_in(dir).empty());
}

TEST(Recovery, several_crashed_files_come_newest_first) {
    const std::string dir = test::temp_dir();
    crash_after_save(dir, session_with(1), current_process_identity());
    crash_after_save(dir, session_with(2), current_process_identity());
    const auto found = find_recoverable(dir);
    ASSERT_EQ(found.size(), 2u);
    // Make the one with two commands clearly older, then clearly newer.
    for (const std::size_t newer : {std::size_t{1}, std::size_t{2}}) {
        for (const auto& c : found) {
            const auto age = c.command_count == newer ? 0s : 3600s;
            fs::last_write_time(c.session_file, fs::file_time_type::clock::now() - age);
        }
        const auto sorted = find_recoverable(dir);
        ASSERT_EQ(sorted.size(), 2u);
        EXPECT_EQ(sorted[0].command_count, newer);
        EXPECT_GT(sorted[0].saved_unix_ms, sorted[1].saved_unix_ms + 3'000'000);
    }
}

TEST(Recovery, a_running_editors_file_is_not_offered) {
    const std::string dir = test::temp_dir();
    RecoveryStore first(dir);
    first.note_change(1);
    ASSERT_EQ(first.save(session_with(2), t0), "");
    // A second editor starting now sees the first one's lock held.
    RecoveryStore second(dir);
    EXPECT_TRUE(find_recoverable(dir).empty());
    // Still not when the lock file is gone (a temp cleaner): then the live pid decides.
    fs::remove(fs::path(dir) / (first.session_file().stem().string() + ".lock"));
    EXPECT_TRUE(find_recoverable(dir).empty());
    EXPECT_TRUE(fs::exists(first.session_file())) << "a finder never removes a live file";
    EXPECT_EQ(first.discard(), "");
}

TEST(Recovery, without_a_lock_file_the_pid_and_its_start_time_decide) {
    const ProcessIdentity self = current_process_identity();
    ASSERT_NE(self.start_ticks, 0u) << "this test needs /proc";
    ProcessIdentity dead{dead_pid(), 0, ""};
    ProcessIdentity reused = self;  // our pid, but a process started at another time
    reused.start_ticks += 1;
    ProcessIdentity other_boot = self;
    other_boot.boot_id = "00000000-0000-0000-0000-000000000000";
    const std::vector<std::pair<ProcessIdentity, bool>> cases = {
        {dead, true}, {reused, true}, {other_boot, true}, {self, false}};
    for (const auto& [owner, offered] : cases) {
        const fs::path dir = fs::path(test::temp_dir()) / std::to_string(offered) /
                             std::to_string(owner.start_ticks) / owner.boot_id.substr(0, 4);
        crash_after_save(dir, session_with(1), owner);
        for (const auto& name : files_in(dir)) {
            if (name.size() > 5 && name.substr(name.size() - 5) == ".lock")
                fs::remove(dir / name);
        }
        const auto found = find_recoverable(dir);
        ASSERT_EQ(found.size(), offered ? 1u : 0u) << "pid " << owner.pid;
        if (offered)
            EXPECT_EQ(found[0].pid, owner.pid);
    }
}

TEST(Recovery, process_is_running_tells_the_living_from_the_dead) {
    const ProcessIdentity self = current_process_identity();
    EXPECT_EQ(self.pid, ::getpid());
    EXPECT_TRUE(process_is_running(self));
    EXPECT_TRUE(process_is_running({self.pid, 0, ""})) << "unknown fields are not compared";
    EXPECT_FALSE(process_is_running({dead_pid(), 0, ""}));
    EXPECT_FALSE(process_is_running({0, 0, ""}));
    ProcessIdentity reused = self;
    reused.start_ticks += 1;
    EXPECT_FALSE(process_is_running(reused));

    // A child that has exited but is not reaped yet is a zombie: kill(pid, 0) still succeeds.
    const pid_t child = ::fork();
    if (child == 0)
        ::_exit(0);
    siginfo_t info;
    ASSERT_EQ(::waitid(P_PID, child, &info, WEXITED | WNOWAIT), 0);  // exited, still a zombie
    EXPECT_EQ(::kill(child, 0), 0);
    EXPECT_FALSE(process_is_running({static_cast<int>(child), 0, ""}));
    int status = 0;
    ::waitpid(child, &status, 0);
}

TEST(Recovery, a_damaged_file_is_reported_with_the_reason) {
    const std::string dir = test::temp_dir();
    crash_after_save(dir, session_with(1), current_process_identity());
    crash_after_save(dir, session_with(2), current_process_identity());
    crash_after_save(dir, session_with(3), current_process_identity());
    auto found = find_recoverable(dir);
    ASSERT_EQ(found.size(), 3u);
    std::map<std::size_t, fs::path> by_count;
    for (const auto& c : found)
        by_count[c.command_count] = c.session_file;
    std::ofstream(by_count[1], std::ios::trunc) << "{\"format\": \"lapedit-session\", \"vers";
    std::ofstream(by_count[2], std::ios::trunc) << R"({"format": "something-else", "version": 1})";
    // A damaged meta file costs only its facts: the session is still offered.
    std::ofstream(fs::path(by_count[3]).replace_extension(".meta.json"), std::ios::trunc) << "[";

    found = find_recoverable(dir);
    ASSERT_EQ(found.size(), 3u);
    std::map<fs::path, RecoveryCandidate> by_file;
    for (const auto& c : found)
        by_file[c.session_file] = c;
    EXPECT_TRUE(by_file[by_count[1]].damaged());
    EXPECT_NE(by_file[by_count[1]].error.find("not valid JSON"), std::string::npos)
        << by_file[by_count[1]].error;
    EXPECT_NE(by_file[by_count[1]].error.find(by_count[1].string()), std::string::npos);
    EXPECT_TRUE(by_file[by_count[2]].damaged());
    EXPECT_NE(by_file[by_count[2]].error.find("\"format\""), std::string::npos)
        << by_file[by_count[2]].error;
    EXPECT_EQ(by_file[by_count[2]].command_count, 0u);
    EXPECT_FALSE(by_file[by_count[3]].damaged()) << by_file[by_count[3]].error;
    EXPECT_EQ(by_file[by_count[3]].command_count, 3u);
    EXPECT_EQ(by_file[by_count[3]].pid, ::getpid()) << "from the file name";
    EXPECT_EQ(by_file[by_count[3]].started_unix_ms, 0);

    for (const auto& c : found)
        EXPECT_EQ(remove_candidate(c), "");
    EXPECT_TRUE(files_in(dir).empty());
    EXPECT_NE(remove_candidate({fs::path(dir) / "notes.json"}), "");
}

TEST(Recovery, leftovers_with_nothing_to_restore_are_cleaned_up) {
    const std::string dir = test::temp_dir();
    crash_after_save(dir, session_with(1), current_process_identity());
    const auto found = find_recoverable(dir);
    ASSERT_EQ(found.size(), 1u);
    // An interrupted write leaves a temporary beside the file.
    std::ofstream(found[0].session_file.string() + ".tmp-abc123") << "{";
    fs::remove(found[0].session_file);
    std::ofstream(fs::path(dir) / "unrelated.txt") << "kept";
    EXPECT_TRUE(find_recoverable(dir).empty());
    EXPECT_EQ(files_in(dir), std::vector<std::string>{"unrelated.txt"});
}

TEST(Recovery, an_unwritable_folder_gives_an_error_not_an_exception) {
    const std::string base = test::temp_dir();
    std::ofstream(base + "/plain-file") << "x";
    RecoveryStore store(base + "/plain-file/recovery");  // a folder below a file
    store.note_change(1);
    const std::string error = store.save(session_with(1), t0);
    EXPECT_NE(error.find("RecoveryStore::save"), std::string::npos) << error;
    EXPECT_NE(error.find("plain-file/recovery"), std::string::npos) << error;
    EXPECT_EQ(store.last_error(), error);
    EXPECT_TRUE(store.dirty());
    // Retried once per interval, not every frame.
    EXPECT_FALSE(store.due(t0 + 1s));
    EXPECT_TRUE(store.due(t0 + 3s));
    EXPECT_EQ(store.discard(), "");
    std::string list_error;
    EXPECT_TRUE(find_recoverable(base + "/plain-file", &list_error).empty());
    EXPECT_NE(list_error, "");
}

TEST(Recovery, a_failing_write_keeps_the_previous_recovery_file) {
    const std::string dir = test::temp_dir();
    RecoveryStore store(dir);
    store.note_change(1);
    ASSERT_EQ(store.save(session_with(2), t0), "");
    const std::string good = recovery_read_file(store.session_file());
    const auto names = files_in(dir);

    // A full disk, also for root: the file size limit makes write() fail with EFBIG.
    rlimit old_limit;
    ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &old_limit), 0);
    rlimit small = old_limit;
    small.rlim_cur = 64;
    const auto old_handler = ::signal(SIGXFSZ, SIG_IGN);
    store.note_change(2);
    ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &small), 0);
    const std::string error = store.save(session_with(40), t0 + 3s);
    ::setrlimit(RLIMIT_FSIZE, &old_limit);
    ::signal(SIGXFSZ, old_handler);

    EXPECT_NE(error.find("File too large"), std::string::npos) << error;
    EXPECT_EQ(recovery_read_file(store.session_file()), good);
    EXPECT_EQ(files_in(dir), names) << "no temporary left behind";
    EXPECT_TRUE(store.dirty());

    if (::geteuid() != 0) {  // root ignores permissions
        fs::permissions(dir, fs::perms::owner_read | fs::perms::owner_exec);
        EXPECT_NE(store.save(session_with(40), t0 + 6s), "");
        fs::permissions(dir, fs::perms::owner_all);
        EXPECT_EQ(recovery_read_file(store.session_file()), good);
    }

    EXPECT_TRUE(store.due(t0 + 9s));
    ASSERT_EQ(store.save(session_with(40), t0 + 9s), "");
    EXPECT_EQ(load_session(store.session_file().string()).commands.size(), 40u);
    EXPECT_EQ(store.discard(), "");
}

TEST(Recovery, a_normal_save_and_a_clean_exit_remove_the_files) {
    const std::string dir = test::temp_dir();
    RecoveryStore store(dir);
    store.note_change(1);
    ASSERT_EQ(store.save(session_with(1), t0), "");
    ASSERT_TRUE(fs::exists(store.session_file()));
    EXPECT_EQ(store.mark_saved(1), "");
    EXPECT_FALSE(fs::exists(store.session_file()));
    EXPECT_FALSE(store.dirty());
    EXPECT_TRUE(find_recoverable(dir).empty());

    // Saved, but an edit came after what was saved: the recovery file must stay.
    store.note_change(2);
    ASSERT_EQ(store.save(session_with(2), t0 + 3s), "");
    store.note_change(3);
    EXPECT_EQ(store.mark_saved(2), "");
    EXPECT_TRUE(fs::exists(store.session_file()));
    EXPECT_TRUE(store.dirty());

    ASSERT_EQ(store.save(session_with(3), t0 + 6s), "");
    EXPECT_EQ(store.discard(), "");
    EXPECT_TRUE(files_in(dir).empty()) << "a clean exit leaves nothing, not even the lock";
    EXPECT_FALSE(store.dirty());

    // The store still works after discard() (a new document in the same editor).
    store.note_change(4);
    ASSERT_EQ(store.save(session_with(1), t0 + 9s), "");
    RecoveryStore other(dir);
    EXPECT_TRUE(find_recoverable(dir).empty()) << "locked again";
    EXPECT_EQ(store.discard(), "");
}

TEST(Recovery, a_recovered_session_replays_to_the_crashed_editors_positions) {
    const std::string dir = test::temp_dir();
    const Mesh mesh = icosphere(3);
    const fs::path mesh_file = fs::path(dir) / "ball.off";
    write_mesh(mesh, mesh_file.string());
    const int handle = 100;
    const Vector3d rest = mesh.positions().row(handle).transpose();
    const auto move = [&](const Vector3d& offset) {
        return json{{"type", "move_anchor"},
                    {"vertex", handle},
                    {"position", recovery_point(rest + offset)}};
    };

    Editor original(mesh);
    original.execute({{"type", "add_anchor"}, {"vertex", 0}, {"kind", "fixed"}});
    original.execute({{"type", "add_anchor"}, {"vertex", handle}, {"kind", "handle"}});
    original.execute(move({0.5, 0, 0}));
    ASSERT_TRUE(original.undo());  // an undone move is not part of what is recovered
    original.execute(move({0.3, 0.2, 0}));
    original.finish();
    ASSERT_EQ(original.take_error(), "");

    {
        Session session;
        // Relative to the current folder, as a mesh given on the command line.
        session.mesh = {fs::relative(mesh_file).string(), mesh.num_vertices(), mesh.num_faces(),
                        sha256_file(mesh_file.string())};
        session.settings = original.initial_settings();
        session.commands = original.commands();
        RecoveryStore store(dir);
        store.note_change(5);
        ASSERT_EQ(store.save(session, t0), "");
    }  // the editor crashes

    const auto found = find_recoverable(dir);
    ASSERT_EQ(found.size(), 1u);
    ASSERT_FALSE(found[0].damaged()) << found[0].error;
    EXPECT_EQ(found[0].command_count, 3u);
    EXPECT_EQ(fs::path(found[0].mesh_path), fs::absolute(mesh_file).lexically_normal());

    // What the next start does when the person accepts.
    const Session session = load_session(found[0].session_file.string());
    const std::string mesh_path = resolve_mesh_path(session, found[0].session_file.string());
    const Mesh reread = read_mesh(mesh_path);
    EXPECT_NO_THROW(check_session_mesh(session, reread, mesh_path, false));
    Editor restored(reread, session.settings);
    for (const CommandJson& c : session.commands)
        restored.execute(c);
    restored.finish();
    ASSERT_EQ(restored.take_error(), "");

    const double diagonal = mesh.bounding_box_diagonal();
    EXPECT_LT((restored.display_positions() - original.display_positions()).cwiseAbs().maxCoeff(),
              1e-12 * diagonal);
    // And both are the least-squares edit with the handle at its last target.
    MatrixXd T(2, 3);
    T.row(0) = mesh.positions().row(0);
    T.row(1) = (rest + Vector3d(0.3, 0.2, 0)).transpose();
    const MatrixXd expected = least_squares_editing(mesh, {0, handle}, T);
    EXPECT_LT((restored.display_positions() - expected).norm(), 1e-10 * expected.norm());
    EXPECT_GT((restored.display_positions() - mesh.positions()).norm(), 0.1) << "nothing moved";
    EXPECT_EQ(remove_candidate(found[0]), "");
}

TEST(Recovery, hostile_recovery_files_are_damaged_not_fatal) {
    // The same files that crashed replay, in the recovery folder, crashed the editor at every
    // start: 60,000 nested objects, and a FIFO (which blocked) in place of the session.
    const std::string dir = test::temp_dir();
    crash_after_save(dir, session_with(1), current_process_identity());
    crash_after_save(dir, session_with(2), current_process_identity());
    auto found = find_recoverable(dir);
    ASSERT_EQ(found.size(), 2u);
    std::map<std::size_t, fs::path> by_count;
    for (const auto& c : found)
        by_count[c.command_count] = c.session_file;
    std::string deep = R"({"format": "lapedit-session", "version": 1, "mesh": {"path": "/m.off"},
        "commands": [{"type": "clear_anchors", "x": )";
    deep += std::string(60000, '[') + std::string(60000, ']') + "}]}";
    std::ofstream(by_count[1], std::ios::trunc) << deep;
    fs::remove(by_count[2]);
    ASSERT_EQ(::mkfifo(by_count[2].c_str(), 0600), 0);
    // A meta file whose pid is 2^32 + pid must not read as this (running) pid.
    const fs::path meta = fs::path(by_count[1]).replace_extension(".meta.json");
    json m = json::parse(recovery_read_file(meta));
    m["pid"] = (1LL << 32) + ::getpid();
    std::ofstream(meta, std::ios::trunc) << m.dump();

    found = find_recoverable(dir);
    ASSERT_EQ(found.size(), 2u);
    for (const auto& c : found) {
        EXPECT_TRUE(c.damaged()) << c.session_file;
        const bool reason = c.error.find("more than 64 deep") != std::string::npos ||
                            c.error.find("a FIFO") != std::string::npos;
        EXPECT_TRUE(reason) << c.error;
    }
}

TEST(Recovery, the_folder_is_private_and_so_are_its_files) {
    const std::string dir = test::temp_dir() + "/state";
    fs::create_directories(dir);
    ::chmod(dir.c_str(), 0777);  // left open by an older lapedit, or a umask
    RecoveryStore store(dir);
    store.note_change(1);
    ASSERT_EQ(store.save(session_with(1), t0), "");
    struct stat st;
    ASSERT_EQ(::stat(dir.c_str(), &st), 0);
    EXPECT_EQ(st.st_mode & 07777, 0700u);
    for (const auto& name : files_in(dir)) {
        ASSERT_EQ(::stat((fs::path(dir) / name).c_str(), &st), 0);
        EXPECT_EQ(st.st_mode & 07777, 0600u) << name;
    }
    EXPECT_EQ(store.discard(), "");
}

TEST(Recovery, a_document_without_a_mesh_file_gets_no_recovery_file) {
    // Such a file could never be restored (load_session refuses an empty mesh path).
    const std::string dir = test::temp_dir();
    RecoveryStore store(dir);
    store.note_change(1);
    Session s = session_with(1);
    s.mesh.path = "";
    const std::string error = store.save(s, t0);
    EXPECT_NE(error.find("has no file"), std::string::npos) << error;
    EXPECT_FALSE(fs::exists(store.session_file()));
}
