#include "ui/file_browser.h"

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <system_error>

#include <imgui.h>
#include <imgui_stdlib.h>

#include "engine/edit/persistence/recovery.h"

namespace lapedit::ui {

namespace fs = std::filesystem;

namespace {

std::string lower(std::string s) {
    std::transform(s.begin(), s.end(), s.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return s;
}

bool less_ignoring_case(const std::string& a, const std::string& b) {
    const std::string la = lower(a), lb = lower(b);
    return la != lb ? la < lb : a < b;  // the raw names break ties, so the order is total
}

// "~" and "~/x" name the home folder, as in a shell.
fs::path expand_home(const std::string& path) {
    if (path.empty() || path[0] != '~' || (path.size() > 1 && path[1] != '/'))
        return fs::path(path);
    const char* home = std::getenv("HOME");
    if (home == nullptr)
        return fs::path(path);
    return fs::path(std::string(home) + path.substr(1));
}

// Absolute and lexically normal, without a trailing separator (except the root itself).
fs::path normalized(const fs::path& path) {
    std::error_code ec;
    fs::path p = path.empty() ? fs::current_path(ec) : fs::absolute(path, ec);
    if (ec)
        p = path;
    p = p.lexically_normal();
    if (!p.has_filename() && p.has_relative_path())
        p = p.parent_path();
    return p;
}

fs::path join(const std::string& directory, const std::string& file_name) {
    const fs::path name = expand_home(file_name);
    return normalized(name.is_absolute() ? name : normalized(expand_home(directory)) / name);
}

std::string trimmed(const std::string& s) {
    const auto first = s.find_first_not_of(" \t");
    if (first == std::string::npos)
        return {};
    return s.substr(first, s.find_last_not_of(" \t") - first + 1);
}

std::string format_size(std::uintmax_t bytes) {
    char text[32];
    if (bytes < 1024) {
        std::snprintf(text, sizeof text, "%ju B", bytes);
    } else if (bytes < 1024 * 1024) {
        std::snprintf(text, sizeof text, "%.1f KB", static_cast<double>(bytes) / 1024.0);
    } else {
        std::snprintf(text, sizeof text, "%.1f MB", static_cast<double>(bytes) / (1024.0 * 1024.0));
    }
    return text;
}

}  // namespace

std::vector<std::string> purpose_extensions(FileBrowserState::Purpose purpose) {
    using P = FileBrowserState::Purpose;
    switch (purpose) {
        case P::OpenMesh:
            return {".off", ".obj", ".ply", ".stl"};
        case P::SaveMesh:
            return {".off", ".obj", ".ply", ".stl"};
        case P::OpenSession:
        case P::SaveSession:
            return {".json"};
        case P::Screenshot:
            return {".png"};
        case P::None:
            break;
    }
    return {};
}

bool is_save_purpose(FileBrowserState::Purpose purpose) {
    using P = FileBrowserState::Purpose;
    return purpose == P::SaveMesh || purpose == P::SaveSession || purpose == P::Screenshot;
}

const char* purpose_title(FileBrowserState::Purpose purpose) {
    using P = FileBrowserState::Purpose;
    switch (purpose) {
        case P::OpenMesh:
            return "Open mesh";
        case P::SaveMesh:
            return "Save mesh as";
        case P::OpenSession:
            return "Open session";
        case P::SaveSession:
            return "Save session as";
        case P::Screenshot:
            return "Save screenshot";
        case P::None:
            break;
    }
    return "Choose a file";
}

bool has_extension(const std::string& name, const std::vector<std::string>& extensions) {
    if (extensions.empty())
        return true;
    const std::string l = lower(name);
    for (const std::string& ext : extensions) {
        const std::string e = lower(ext);
        // The extension alone (".off") is a hidden file, not an OFF file.
        if (l.size() > e.size() && l.compare(l.size() - e.size(), e.size(), e) == 0)
            return true;
    }
    return false;
}

DirectoryListing list_directory(const std::string& directory,
                                const std::vector<std::string>& extensions, bool show_hidden) {
    DirectoryListing listing;
    const fs::path dir = normalized(expand_home(directory));
    std::error_code ec;
    fs::directory_iterator it(dir, fs::directory_options::skip_permission_denied, ec);
    if (ec) {
        listing.error = "cannot read folder '" + dir.string() + "': " + ec.message();
        return listing;
    }
    std::vector<DirectoryEntry> folders, files;
    for (; it != fs::directory_iterator(); it.increment(ec)) {
        if (ec)
            break;
        const std::string name = it->path().filename().string();
        if (!show_hidden && !name.empty() && name[0] == '.')
            continue;
        std::error_code entry_ec;
        // Follows symbolic links: a link to a folder is entered like a folder.
        if (it->is_directory(entry_ec)) {
            folders.push_back({name, true, 0});
            continue;
        }
        if (entry_ec)
            continue;
        const bool regular = it->is_regular_file(entry_ec);
        if (entry_ec || !regular || !has_extension(name, extensions))
            continue;
        const std::uintmax_t size = it->file_size(entry_ec);
        files.push_back({name, false, entry_ec ? 0 : size});
    }
    if (ec) {
        listing.error = "cannot read all of folder '" + dir.string() + "': " + ec.message();
    }
    const auto by_name = [](const DirectoryEntry& a, const DirectoryEntry& b) {
        return less_ignoring_case(a.name, b.name);
    };
    std::sort(folders.begin(), folders.end(), by_name);
    std::sort(files.begin(), files.end(), by_name);
    listing.entries = std::move(folders);
    listing.entries.insert(listing.entries.end(), files.begin(), files.end());
    return listing;
}

std::string absolute_directory(const std::string& path) {
    return normalized(expand_home(path)).string();
}

std::string parent_directory(const std::string& directory) {
    const fs::path p = normalized(expand_home(directory));
    return p.has_relative_path() ? p.parent_path().string() : p.string();
}

SaveTarget resolve_save_target(const std::string& directory, const std::string& file_name,
                               const std::vector<std::string>& extensions) {
    SaveTarget target;
    const std::string name = trimmed(file_name);
    if (name.empty()) {
        target.error = "type a file name";
        return target;
    }
    if (name.back() == '/') {
        target.error = "'" + name + "' names a folder, not a file";
        return target;
    }
    fs::path path = join(directory, name);
    if (!has_extension(path.filename().string(), extensions))
        path += extensions.front();
    std::error_code ec;
    const fs::path parent = path.parent_path();
    if (!fs::is_directory(parent, ec)) {
        target.error = "folder '" + parent.string() + "' does not exist";
        return target;
    }
    const fs::file_status status = fs::status(path, ec);
    if (fs::is_directory(status)) {
        target.error = "'" + path.string() + "' is a folder";
        return target;
    }
    target.exists = fs::exists(status);
    target.path = path.string();
    return target;
}

SaveTarget resolve_open_target(const std::string& directory, const std::string& file_name) {
    SaveTarget target;
    const std::string name = trimmed(file_name);
    if (name.empty()) {
        target.error = "choose a file";
        return target;
    }
    const fs::path path = join(directory, name);
    std::error_code ec;
    const fs::file_status status = fs::status(path, ec);
    if (!fs::exists(status)) {
        target.error = "no file '" + path.string() + "'";
        return target;
    }
    if (!fs::is_regular_file(status)) {
        target.error = "'" + path.string() + "' is not a regular file";
        return target;
    }
    if (!std::ifstream(path).good()) {
        target.error = "cannot read '" + path.string() + "'";
        return target;
    }
    target.exists = true;
    target.path = path.string();
    return target;
}

std::string first_free_name(const std::string& directory, const std::string& stem,
                            const std::string& extension) {
    const fs::path dir = normalized(expand_home(directory));
    // Bounded so a folder full of shots cannot hang the UI; the last candidate then wins.
    std::string name = stem + extension;
    for (int i = 2; i <= 10000; ++i) {
        std::error_code ec;
        if (!fs::exists(dir / name, ec) && !ec)
            break;
        name = stem + "_" + std::to_string(i) + extension;
    }
    return name;
}

std::string default_save_name(FileBrowserState::Purpose purpose, const std::string& mesh_path,
                              const std::string& directory) {
    using P = FileBrowserState::Purpose;
    const std::string stem =
        mesh_path.empty() ? std::string("mesh") : fs::path(mesh_path).stem().string();
    switch (purpose) {
        case P::SaveMesh: {
            // Never the mesh's own name: a session refers to that file by its hash.
            const std::string ext = fs::path(mesh_path).extension().string();
            const std::vector<std::string> writable = purpose_extensions(P::SaveMesh);
            const bool keep = has_extension("m" + ext, writable);
            return stem + "_edited" + (keep ? lower(ext) : writable.front());
        }
        case P::SaveSession:
            return stem + ".json";
        case P::Screenshot:
            return first_free_name(directory, stem, ".png");
        case P::OpenMesh:
        case P::OpenSession:
        case P::None:
            break;
    }
    return {};
}

bool is_session_path(const std::string& path) {
    return has_extension(path, {".json"});
}

bool is_openable_path(const std::string& path) {
    return is_session_path(path) ||
           has_extension(path, purpose_extensions(FileBrowserState::Purpose::OpenMesh));
}

bool is_recent_candidate(const std::string& path) {
    return !path.empty() && !is_recovery_file(path);
}

void add_recent_file(std::vector<std::string>& recent, const std::string& path, size_t max_count) {
    if (!is_recent_candidate(path))
        return;
    recent.erase(std::remove(recent.begin(), recent.end(), path), recent.end());
    recent.insert(recent.begin(), path);
    if (recent.size() > max_count)
        recent.resize(max_count);
}

void prune_recent_files(std::vector<std::string>& recent) {
    std::erase_if(recent, [](const std::string& path) {
        std::error_code ec;
        return !is_recent_candidate(path) || !std::filesystem::is_regular_file(path, ec);
    });
}

void open_file_browser(FileBrowserState& state, FileBrowserState::Purpose purpose,
                       const std::string& suggested_name) {
    state.purpose = purpose;
    state.open_requested = true;
    state.extensions = purpose_extensions(purpose);
    state.file_name = is_save_purpose(purpose) ? suggested_name : std::string();
    state.error.clear();
    state.confirm_overwrite.clear();
    state.show_all = false;
    state.listing_valid = false;
}

void set_browser_directory(FileBrowserState& state, const std::string& directory) {
    const std::string dir = absolute_directory(directory);
    DirectoryListing listing = list_directory(
        dir, state.show_all ? std::vector<std::string>{} : state.extensions, state.show_hidden);
    const bool failed = !listing.error.empty() && listing.entries.empty();
    if (failed && state.listing_valid && dir != state.listed_directory) {
        // Stay where we were, so the person can pick another folder from the listing.
        state.error = listing.error;
        state.directory_field = state.directory;
        return;
    }
    state.error = listing.error;
    state.directory = dir;
    state.directory_field = dir;
    state.listing = std::move(listing);
    state.listed_directory = dir;
    state.listing_valid = true;
}

void refresh_file_browser(FileBrowserState& state) {
    set_browser_directory(state, state.directory);
}

bool file_browser(FileBrowserState& state, std::string& chosen) {
    // "###" keeps one popup id whatever the title says.
    constexpr const char* kPopupId = "###file_browser";
    if (state.open_requested) {
        state.open_requested = false;
        state.listing_valid = false;
        set_browser_directory(state, state.directory);
        ImGui::OpenPopup(kPopupId);
    }
    if (state.purpose == FileBrowserState::Purpose::None)
        return false;

    const ImGuiViewport* viewport = ImGui::GetMainViewport();
    ImGui::SetNextWindowPos(viewport->GetCenter(), ImGuiCond_Appearing, ImVec2(0.5f, 0.5f));
    ImGui::SetNextWindowSize(ImVec2(640, 440), ImGuiCond_Appearing);
    const std::string title = std::string(purpose_title(state.purpose)) + kPopupId;
    bool keep_open = true;
    if (!ImGui::BeginPopupModal(title.c_str(), &keep_open)) {
        if (!keep_open)  // the window's close button
            state.purpose = FileBrowserState::Purpose::None;
        return false;
    }
    if (!state.listing_valid || state.listed_directory != state.directory)
        set_browser_directory(state, state.directory);

    const bool saving = is_save_purpose(state.purpose);
    bool confirmed = false;
    bool close = false;
    bool accepted = false;
    std::string enter;  // folder to enter once the listing is no longer being drawn

    ImGui::AlignTextToFramePadding();
    ImGui::TextUnformatted("Folder");
    ImGui::SameLine();
    ImGui::SetNextItemWidth(-120.0f);
    if (ImGui::InputText("##folder", &state.directory_field,
                         ImGuiInputTextFlags_EnterReturnsTrue)) {
        // A file typed into the folder field: go to its folder and pick it.
        std::error_code ec;
        const fs::path typed = normalized(expand_home(state.directory_field));
        if (fs::is_regular_file(typed, ec)) {
            enter = typed.parent_path().string();
            state.file_name = typed.filename().string();
        } else {
            enter = state.directory_field;
        }
    }
    ImGui::SameLine();
    if (ImGui::Button("Up"))
        enter = parent_directory(state.directory);
    ImGui::SameLine();
    if (ImGui::Button("Refresh"))
        refresh_file_browser(state);

    std::string filter;
    for (const std::string& ext : state.extensions)
        filter += (filter.empty() ? "" : " ") + ext;
    ImGui::TextDisabled("Showing %s",
                        state.show_all || filter.empty() ? "all files" : filter.c_str());
    ImGui::SameLine();
    if (ImGui::Checkbox("All files", &state.show_all))
        refresh_file_browser(state);
    ImGui::SameLine();
    if (ImGui::Checkbox("Hidden", &state.show_hidden))
        refresh_file_browser(state);

    if (!state.error.empty()) {
        ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(1.0f, 0.45f, 0.4f, 1.0f));
        ImGui::TextWrapped("%s", state.error.c_str());
        ImGui::PopStyleColor();
    }

    const float footer = ImGui::GetFrameHeightWithSpacing() * 2.0f + 8.0f;
    const ImGuiTableFlags table_flags = ImGuiTableFlags_ScrollY | ImGuiTableFlags_RowBg |
                                        ImGuiTableFlags_BordersOuter |
                                        ImGuiTableFlags_SizingStretchProp;
    if (ImGui::BeginTable("##entries", 2, table_flags, ImVec2(0.0f, -footer))) {
        ImGui::TableSetupScrollFreeze(0, 1);
        ImGui::TableSetupColumn("Name", ImGuiTableColumnFlags_WidthStretch, 4.0f);
        ImGui::TableSetupColumn("Size", ImGuiTableColumnFlags_WidthStretch, 1.0f);
        ImGui::TableHeadersRow();
        // Folders open on one click; files are picked by one and confirmed by a double click.
        const ImGuiSelectableFlags folder_flags = ImGuiSelectableFlags_SpanAllColumns;
        const ImGuiSelectableFlags file_flags =
            folder_flags | ImGuiSelectableFlags_AllowDoubleClick;
        if (parent_directory(state.directory) != state.directory) {
            ImGui::TableNextRow();
            ImGui::TableNextColumn();
            if (ImGui::Selectable("../", false, folder_flags))
                enter = parent_directory(state.directory);
        }
        // Only the visible rows are submitted: a folder of thousands of files stays cheap.
        ImGuiListClipper clipper;
        clipper.Begin(static_cast<int>(state.listing.entries.size()));
        while (clipper.Step()) {
            for (int i = clipper.DisplayStart; i < clipper.DisplayEnd; ++i) {
                const DirectoryEntry& entry = state.listing.entries[i];
                ImGui::PushID(i);
                ImGui::TableNextRow();
                ImGui::TableNextColumn();
                if (entry.is_directory) {
                    const std::string label = entry.name + "/";
                    if (ImGui::Selectable(label.c_str(), false, folder_flags))
                        enter = (fs::path(state.directory) / entry.name).string();
                } else {
                    // The first click of a double click picks the file, so a double click
                    // that starts on a folder does not confirm the file that lands under it.
                    const bool was_picked = entry.name == state.file_name;
                    if (ImGui::Selectable(entry.name.c_str(), was_picked, file_flags)) {
                        state.file_name = entry.name;
                        state.confirm_overwrite.clear();
                        if (was_picked && ImGui::IsMouseDoubleClicked(0))
                            confirmed = true;
                    }
                    ImGui::TableNextColumn();
                    ImGui::TextDisabled("%s", format_size(entry.size).c_str());
                }
                ImGui::PopID();
            }
        }
        ImGui::EndTable();
    }

    ImGui::AlignTextToFramePadding();
    ImGui::TextUnformatted(saving ? "File name" : "File");
    ImGui::SameLine();
    ImGui::SetNextItemWidth(-1.0f);
    if (ImGui::IsWindowAppearing())
        ImGui::SetKeyboardFocusHere();  // type a name and press Enter, no mouse needed
    if (ImGui::InputText("##name", &state.file_name, ImGuiInputTextFlags_EnterReturnsTrue))
        confirmed = true;
    if (ImGui::IsItemEdited())
        state.confirm_overwrite.clear();

    if (!state.confirm_overwrite.empty()) {
        ImGui::TextColored(ImVec4(1.0f, 0.8f, 0.3f, 1.0f), "'%s' exists.",
                           fs::path(state.confirm_overwrite).filename().string().c_str());
        ImGui::SameLine();
        if (ImGui::Button("Overwrite")) {
            chosen = state.confirm_overwrite;
            accepted = close = true;
        }
        ImGui::SameLine();
        if (ImGui::Button("Keep it"))
            state.confirm_overwrite.clear();
    } else {
        if (ImGui::Button(saving ? "Save" : "Open", ImVec2(90.0f, 0.0f)))
            confirmed = true;
        ImGui::SameLine();
        if (ImGui::Button("Cancel", ImVec2(90.0f, 0.0f)))
            close = true;
    }
    if (ImGui::IsWindowFocused(ImGuiFocusedFlags_RootAndChildWindows) &&
        ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Escape), false))
        close = true;

    if (confirmed && !close) {
        const SaveTarget target =
            saving ? resolve_save_target(state.directory, state.file_name, state.extensions)
                   : resolve_open_target(state.directory, state.file_name);
        if (!target.error.empty()) {
            state.error = target.error;
        } else if (saving && target.exists) {
            state.confirm_overwrite = target.path;
        } else {
            chosen = target.path;
            accepted = close = true;
        }
    }
    if (!enter.empty() && !close) {
        set_browser_directory(state, enter);
        if (!saving)
            state.file_name.clear();
    }

    if (close) {
        state.confirm_overwrite.clear();
        state.error.clear();
        state.purpose = FileBrowserState::Purpose::None;
        ImGui::CloseCurrentPopup();
    }
    ImGui::EndPopup();
    return accepted;
}

}  // namespace lapedit::ui
