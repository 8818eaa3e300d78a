#include "tests/gui/gui_driver.h"

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <thread>

#include <fcntl.h>
#include <gtest/gtest.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

extern char** environ;

namespace lapedit::test {

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

//! Our environment with `changes` applied ("NAME=value" sets, "NAME" unsets).
std::vector<std::string> child_environment(const std::vector<std::string>& changes) {
    std::vector<std::string> env;
    for (char** e = environ; *e; ++e)
        env.emplace_back(*e);
    for (const std::string& c : changes) {
        const std::string name = c.substr(0, c.find('='));
        env.erase(std::remove_if(env.begin(), env.end(),
                                 [&](const std::string& e) { return e.rfind(name + "=", 0) == 0; }),
                  env.end());
        if (c.find('=') != std::string::npos)
            env.push_back(c);
    }
    return env;
}

std::vector<char*> c_strings(std::vector<std::string>& v) {
    std::vector<char*> out;
    for (std::string& s : v)
        out.push_back(s.data());
    out.push_back(nullptr);
    return out;
}

std::string join(const std::vector<std::string>& argv) {
    std::string s;
    for (const std::string& a : argv) {
        if (!s.empty())
            s += ' ';
        const bool quote = a.find_first_of(" \t\"'") != std::string::npos;
        s += quote ? "'" + a + "'" : a;
    }
    return s;
}

int decode_status(int status) {
    if (WIFEXITED(status))
        return WEXITSTATUS(status);
    if (WIFSIGNALED(status))
        return 128 + WTERMSIG(status);
    return -1;
}

}  // namespace

Process::Process(std::vector<std::string> argv, const std::vector<std::string>& env,
                 const std::string& cwd, const std::string& stdout_path,
                 const std::string& stderr_path)
    : argv_(std::move(argv)), stdout_path_(stdout_path), stderr_path_(stderr_path) {
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, stdout_path.c_str(),
                                     O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, stderr_path.c_str(),
                                     O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (!cwd.empty())
        posix_spawn_file_actions_addchdir_np(&actions, cwd.c_str());
    std::vector<std::string> args = argv_;
    std::vector<std::string> envs = child_environment(env);
    std::vector<char*> c_args = c_strings(args), c_env = c_strings(envs);
    const int rc = posix_spawnp(&pid_, c_args[0], &actions, nullptr, c_args.data(), c_env.data());
    posix_spawn_file_actions_destroy(&actions);
    if (rc != 0) {
        pid_ = -1;
        throw GuiTestError("cannot start " + join(argv_) + ": " + std::strerror(rc));
    }
}

Process::~Process() {
    if (running()) {
        ::kill(pid_, SIGKILL);
        int status = 0;
        ::waitpid(pid_, &status, 0);
    }
}

bool Process::running() {
    if (pid_ < 0 || exit_code_)
        return false;
    int status = 0;
    const pid_t r = ::waitpid(pid_, &status, WNOHANG);
    if (r == pid_) {
        exit_code_ = decode_status(status);
        return false;
    }
    return r == 0;
}

std::optional<int> Process::wait_for_exit(Millis timeout) {
    wait_until([this] { return !running(); }, timeout);
    return exit_code_;
}

std::string Process::stdout_text() const {
    return read_text(stdout_path_);
}

std::string Process::stderr_text() const {
    return read_text(stderr_path_);
}

std::string Process::describe() const {
    return "$ " + join(argv_) + "\n--- stdout (" + stdout_path_ + ")\n" + stdout_text() +
           "--- stderr (" + stderr_path_ + ")\n" + stderr_text() + "---";
}

RunResult run_command(const std::vector<std::string>& argv, const std::vector<std::string>& env,
                      const std::string& log_prefix, Millis timeout) {
    Process p(argv, env, "", log_prefix + ".out", log_prefix + ".err");
    const std::optional<int> rc = p.wait_for_exit(timeout);
    if (!rc) {
        throw GuiTestError("timed out after " + std::to_string(timeout.count()) + " ms:\n" +
                           p.describe());
    }
    return {*rc, p.stdout_text(), p.stderr_text()};
}

bool wait_until(const std::function<bool()>& condition, Millis timeout) {
    const auto deadline = Clock::now() + timeout;
    for (;;) {
        if (condition())
            return true;
        if (Clock::now() >= deadline)
            return false;
        std::this_thread::sleep_for(Millis(10));
    }
}

std::string read_text(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

std::string XInput::xdotool(const std::vector<std::string>& args) {
    std::vector<std::string> argv = {"xdotool"};
    argv.insert(argv.end(), args.begin(), args.end());
    const RunResult r =
        run_command(argv, {}, log_prefix_ + "-" + std::to_string(calls_++ % 4), Millis(20000));
    if (r.exit_code != 0) {
        throw GuiTestError("$ " + join(argv) + " failed (" + std::to_string(r.exit_code) +
                           "): " + r.err);
    }
    return r.out;
}

unsigned long XInput::wait_for_window(const std::string& name_regex, Millis timeout) {
    unsigned long id = 0;
    // Polled rather than `search --sync`, which would wait forever if the editor died.
    wait_until(
        [&] {
            std::vector<std::string> argv = {"xdotool", "search", "--onlyvisible", "--name",
                                             name_regex};
            const RunResult r = run_command(argv, {}, log_prefix_ + "-search", Millis(20000));
            if (r.exit_code != 0 || r.out.empty())
                return false;
            id = std::stoul(r.out);
            return true;
        },
        timeout);
    if (id == 0)
        throw GuiTestError("no window named /" + name_regex + "/ appeared");
    return id;
}

std::string XInput::window_name(unsigned long window) {
    std::string s = xdotool({"getwindowname", std::to_string(window)});
    while (!s.empty() && (s.back() == '\n' || s.back() == '\r'))
        s.pop_back();
    return s;
}

XInput::Geometry XInput::window_geometry(unsigned long window) {
    // X=.. Y=.. WIDTH=.. HEIGHT=.. lines.
    std::istringstream in(xdotool({"getwindowgeometry", "--shell", std::to_string(window)}));
    Geometry g;
    for (std::string line; std::getline(in, line);) {
        const size_t eq = line.find('=');
        if (eq == std::string::npos)
            continue;
        const std::string key = line.substr(0, eq);
        const int value = std::atoi(line.c_str() + eq + 1);
        if (key == "X")
            g.x = value;
        else if (key == "Y")
            g.y = value;
        else if (key == "WIDTH")
            g.width = value;
        else if (key == "HEIGHT")
            g.height = value;
    }
    return g;
}

void XInput::move(int x, int y) {
    xdotool({"mousemove", "--sync", std::to_string(x), std::to_string(y)});
}
void XInput::button_down(int button) {
    xdotool({"mousedown", std::to_string(button)});
}
void XInput::button_up(int button) {
    xdotool({"mouseup", std::to_string(button)});
}
void XInput::key_down(const std::string& key) {
    xdotool({"keydown", key});
}
void XInput::key_up(const std::string& key) {
    xdotool({"keyup", key});
}

Millis input_step() {
    if (const char* s = std::getenv("LAPEDIT_GUI_STEP_MS"); s && std::atoi(s) > 0)
        return Millis(std::atoi(s));
    return Millis(200);
}

void pause_step(int steps) {
    std::this_thread::sleep_for(input_step() * steps);
}

std::string lapedit_binary() {
    return std::string(LAPEDIT_BIN_DIR) + "/lapedit";
}

int run_gui_tests(int argc, char** argv) {
    const char* under = std::getenv("LAPEDIT_GUI_UNDER_XVFB");
    if (under && std::string(under) == "1") {
        ::testing::InitGoogleTest(&argc, argv);
        return RUN_ALL_TESTS();
    }
    // Our own X server: the test moves the pointer and types, which must never happen on the
    // display of the person who runs it.
    ::setenv("LAPEDIT_GUI_UNDER_XVFB", "1", 1);
    std::error_code ec;
    const std::string self = fs::canonical("/proc/self/exe", ec).string();
    std::vector<std::string> args = {"xvfb-run", "-a", "-s",
                                     "-screen 0 1600x1000x24 -noreset -ardelay 60000 "
                                     "-arinterval 60000",
                                     ec ? std::string(argv[0]) : self};
    for (int i = 1; i < argc; ++i)
        args.emplace_back(argv[i]);
    std::vector<char*> c_args = c_strings(args);
    ::execvp("xvfb-run", c_args.data());
    std::cerr << "cannot run xvfb-run (" << std::strerror(errno)
              << "): the GUI tests need Xvfb (apt-get install xvfb xdotool)\n";
    return 1;
}

}  // namespace lapedit::test

int main(int argc, char** argv) {
    return lapedit::test::run_gui_tests(argc, argv);
}
