#pragma once

//! \file An ImGui file browser (no native dialog library): a modal that lists a directory,
//! filters by extension, and returns the chosen path. The listing is read when the folder
//! changes and kept in the state, not read again every frame. Nothing here throws: file system
//! errors (an unreadable folder, a missing file) are shown inside the browser.
//!
//! The pure helpers (listing, path checks, default names) are separate so tests run them on a
//! temporary directory without ImGui.

#include <cstdint>
#include <string>
#include <vector>

namespace lapedit::ui {

//! One row of a listing.
struct DirectoryEntry {
    std::string name;  //!< file name only
    bool is_directory = false;
    std::uintmax_t size = 0;  //!< bytes, files only
};

//! A directory read once: folders first, then the files that pass the filter.
struct DirectoryListing {
    std::vector<DirectoryEntry> entries;
    //! Non-empty when the folder could not be read, or not all of it.
    std::string error;
};

struct FileBrowserState {
    enum class Purpose { None, OpenMesh, SaveMesh, OpenSession, SaveSession, Screenshot };
    Purpose purpose = Purpose::None;
    bool open_requested = false;  //!< set by the menu; the browser opens its popup next frame
    std::string directory;        //!< current folder ("" = the working directory)
    std::string file_name;        //!< the name field (save modes; open modes: the selection)
    std::vector<std::string> extensions;  //!< e.g. {".off", ".obj"}; empty = all files
    std::string error;                    //!< shown inside the browser, cleared on success

    bool show_hidden = false;  //!< list names starting with '.'
    bool show_all = false;     //!< ignore the extension filter
    //! The editable folder field; applied on Enter.
    std::string directory_field;
    //! The cached listing and what it was read for; refresh_file_browser() rereads it.
    DirectoryListing listing;
    std::string listed_directory;
    bool listing_valid = false;
    //! A save target that exists, waiting for "Overwrite" (empty: no question pending).
    std::string confirm_overwrite;

    //! Quit was asked with unsaved edits: file_dialogs asks before out.quit is set.
    bool quit_requested = false;
    //! The quit question's Save opened the "Save session as" browser: quit once it saved
    //! (cleared when the browser is cancelled).
    bool quit_after_save = false;

    //! A file to open in place of the document (OpenMesh or OpenSession; None: nothing).
    struct PendingOpen {
        Purpose purpose = Purpose::None;
        std::string path;
        bool pending() const { return purpose != Purpose::None; }
    };
    //! An open asked with unsaved edits (any door: the browser, Recent files, a drop): it
    //! waits for the replace question's Save / Discard / Cancel (file_dialogs asks).
    PendingOpen replace_requested;
    //! The replace question's Save opened the "Save session as" browser: open this once the
    //! session saved (cleared when the browser is cancelled).
    PendingOpen open_after_save;
};

//! Extensions accepted for a purpose, the first being the default for new files: meshes
//! {.off .obj .ply .stl} to open and to save,
//! sessions {.json}, screenshots {.png}.
std::vector<std::string> purpose_extensions(FileBrowserState::Purpose purpose);
//! Whether the purpose writes a file (a name field, overwrite confirmation).
bool is_save_purpose(FileBrowserState::Purpose purpose);
//! Title of the browser window and label of its confirm button.
const char* purpose_title(FileBrowserState::Purpose purpose);

//! Whether `name` ends with one of `extensions` (case-insensitive); true when they are empty.
bool has_extension(const std::string& name, const std::vector<std::string>& extensions);

//! Reads `directory`: sub-folders first, then regular files whose extension passes (all files
//! when `extensions` is empty), each group sorted by name ignoring case. Names starting with
//! '.' are left out unless `show_hidden`. Entries that cannot be inspected are skipped; a folder
//! that cannot be read gives an error naming it.
DirectoryListing list_directory(const std::string& directory,
                                const std::vector<std::string>& extensions,
                                bool show_hidden = false);

//! The absolute, lexically normal form of `path` ("" = the working directory).
std::string absolute_directory(const std::string& path);
//! The folder above `directory` (absolute); the root is its own parent.
std::string parent_directory(const std::string& directory);

//! Where a save goes, or why it cannot.
struct SaveTarget {
    std::string path;     //!< empty when `error` is set
    std::string error;    //!< what is wrong with the name or the folder
    bool exists = false;  //!< a file is already there (ask before overwriting)
};

//! Joins `directory` and `file_name` for a save: a name without one of `extensions` gets the
//! first appended; an absolute name is used as it is. Errors: an empty name, a name that is a
//! folder, a folder that does not exist.
SaveTarget resolve_save_target(const std::string& directory, const std::string& file_name,
                               const std::vector<std::string>& extensions);

//! Joins `directory` and `file_name` for opening (an absolute name as it is) and checks that it
//! is a readable regular file; `error` says why not.
SaveTarget resolve_open_target(const std::string& directory, const std::string& file_name);

//! `stem` + `extension` if no such file is in `directory`, else `stem_2` + `extension`,
//! `stem_3`, ... (the first free one). A file name, not a path.
std::string first_free_name(const std::string& directory, const std::string& stem,
                            const std::string& extension);

//! The name the browser proposes for a save: the mesh's stem with the purpose's extension
//! (screenshots: the first free "<stem>_shot.png" in `directory`); "mesh" without a mesh.
std::string default_save_name(FileBrowserState::Purpose purpose, const std::string& mesh_path,
                              const std::string& directory);

//! Whether `path` names a session (.json) rather than a mesh; for recent files and drops.
bool is_session_path(const std::string& path);
//! Whether `path` has an extension the editor can open (a mesh format or .json).
bool is_openable_path(const std::string& path);

//! Whether `path` may be listed in Recent files: what a person opens or saves, never an
//! internal file (a recovery file, engine/edit/persistence/recovery.h).
bool is_recent_candidate(const std::string& path);
//! Puts `path` first in `recent` (removing an older copy) and keeps at most `max_count`; an
//! internal file is not added.
void add_recent_file(std::vector<std::string>& recent, const std::string& path,
                     size_t max_count = 10);
//! Drops the entries of `recent` that cannot be opened again: files that are gone, internal
//! files (a list written before they were left out).
void prune_recent_files(std::vector<std::string>& recent);

//! Asks the browser to open for `purpose` next frame, with its extensions and, for saves,
//! `suggested_name` in the name field (open modes clear it).
void open_file_browser(FileBrowserState& state, FileBrowserState::Purpose purpose,
                       const std::string& suggested_name = {});

//! Moves the browser to `directory` and rereads the listing (an error stays in state.error and
//! the folder does not change).
void set_browser_directory(FileBrowserState& state, const std::string& directory);
//! Rereads the current folder.
void refresh_file_browser(FileBrowserState& state);

//! Draws the browser if open; returns true with the chosen path in `chosen` when the person
//! confirms (for saves, after the overwrite question).
bool file_browser(FileBrowserState& state, std::string& chosen);

}  // namespace lapedit::ui
