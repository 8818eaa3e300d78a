#pragma once

// Driving the real `lapedit` window from a test: child processes with their output in files,
// polling with deadlines instead of fixed sleeps, and X input through xdotool (XTEST, the same
// path a person's mouse and keyboard take). The tests run under their own Xvfb server:
// run_gui_tests() re-executes the test binary under `xvfb-run -a` unless it already is, so a
// GUI test never moves the pointer on a developer's desktop.

#include <chrono>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <sys/types.h>

namespace lapedit::test {

using Millis = std::chrono::milliseconds;

//! A failed step of a GUI test (a timeout, a tool that failed); the message says which.
struct GuiTestError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

//! A child process started with posix_spawn, its stdout and stderr in files.
class Process {
public:
    //! \param env  changes to this process's environment: "NAME=value" sets, "NAME" unsets.
    //! \param cwd  working directory of the child ("" keeps ours).
    //! \throw GuiTestError if it cannot be started.
    Process(std::vector<std::string> argv, const std::vector<std::string>& env,
            const std::string& cwd, const std::string& stdout_path, const std::string& stderr_path);
    //! Kills the child (SIGKILL) if it still runs and reaps it.
    ~Process();
    Process(const Process&) = delete;
    Process& operator=(const Process&) = delete;

    //! The exit code (128 + signal for a signal) once the child exited within `timeout`.
    std::optional<int> wait_for_exit(Millis timeout);
    bool running();
    pid_t pid() const { return pid_; }
    //! The command line and what it printed so far, for failure messages.
    std::string describe() const;
    std::string stdout_text() const;
    std::string stderr_text() const;

private:
    std::vector<std::string> argv_;
    std::string stdout_path_, stderr_path_;
    pid_t pid_ = -1;
    std::optional<int> exit_code_;
};

struct RunResult {
    int exit_code = -1;
    std::string out, err;
};

//! Runs a command to completion (killed after `timeout`, which throws GuiTestError).
RunResult run_command(const std::vector<std::string>& argv, const std::vector<std::string>& env,
                      const std::string& log_prefix, Millis timeout = Millis(60000));

//! Polls `condition` every few milliseconds until it holds; false once `timeout` passed.
bool wait_until(const std::function<bool()>& condition, Millis timeout);

//! The whole contents of a file ("" if it cannot be read).
std::string read_text(const std::string& path);

//! xdotool on the test's X server. Each call fails the step (throws) if xdotool does.
class XInput {
public:
    //! \param log_prefix  where each call's output goes (prefix + ".out"/".err").
    explicit XInput(std::string log_prefix) : log_prefix_(std::move(log_prefix)) {}

    //! Runs `xdotool args...` and returns its stdout.
    std::string xdotool(const std::vector<std::string>& args);
    //! The first window whose name matches `name_regex`, waiting up to `timeout` for it.
    unsigned long wait_for_window(const std::string& name_regex, Millis timeout);
    std::string window_name(unsigned long window);
    //! Top-left corner of the window on the screen and its size.
    struct Geometry {
        int x = 0, y = 0, width = 0, height = 0;
    };
    Geometry window_geometry(unsigned long window);

    void move(int x, int y);
    void button_down(int button = 1);
    void button_up(int button = 1);
    void key_down(const std::string& key);
    void key_up(const std::string& key);

private:
    std::string log_prefix_;
    int calls_ = 0;
};

//! The pause after each input event so that the editor draws a frame that sees it. Dear ImGui
//! 1.86 samples the key and button state once per frame (no event queue), so a key pressed and
//! released within one frame would be lost. LAPEDIT_GUI_STEP_MS overrides it (slow machines).
Millis input_step();
void pause_step(int steps = 1);

//! main() of a GUI test binary: under Xvfb already (LAPEDIT_GUI_UNDER_XVFB=1, set by the ctest
//! command and by the re-exec), runs the GoogleTest suite; otherwise re-executes itself under
//! `xvfb-run -a -s "-screen 0 1600x1000x24 -noreset -ardelay 60000 -arinterval 60000"` (no
//! autorepeat: see tests/gui/CMakeLists.txt).
int run_gui_tests(int argc, char** argv);

//! Where bin/lapedit is.
std::string lapedit_binary();

}  // namespace lapedit::test
