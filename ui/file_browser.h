#pragma once

//! \file An ImGui file browser (no native dialog library): a modal that lists a directory,
//! filters by extension, and returns the chosen path.

#include <string>
#include <vector>

namespace lapedit::ui {

struct FileBrowserState {
    enum class Purpose { None, OpenMesh, SaveMesh, OpenSession, SaveSession, Screenshot };
    Purpose purpose = Purpose::None;
    bool open_requested = false;  //!< set by the menu; the browser opens its popup next frame
    std::string directory;        //!< current folder ("" = the working directory)
    std::string file_name;        //!< the name field (save modes)
    std::vector<std::string> extensions;  //!< e.g. {".off", ".obj"}; empty = all files
    std::string error;
};

//! Asks the browser to open for `purpose` next frame.
void open_file_browser(FileBrowserState& state, FileBrowserState::Purpose purpose);

//! Draws the browser if open; returns true with the chosen path in `chosen` when the person
//! confirms.
bool file_browser(FileBrowserState& state, std::string& chosen);

}  // namespace lapedit::ui
