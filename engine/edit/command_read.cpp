#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdint>
#include <optional>
#include <set>
#include <string>
#include <utility>

#include "engine/edit/command_checks.h"
#include "engine/edit/command_table.h"
#include "engine/edit/command_types.h"
#include "engine/edit/commands.h"
#include "engine/edit/persistence/json_read.h"
#include "engine/geometry/core/exceptions.h"

// command_from_json and camera_from_json: a command's JSON object to its struct, through the
// table's fields, then the checks of command_checks.h.

namespace lapedit {

using nlohmann::json;

namespace {

//! Reads the fields of one command from its JSON object, with messages that name the command
//! type and the argument.
class Reader : public command_table::CommandFault {
public:
    Reader(const json& j, std::string type) : command_table::CommandFault(std::move(type)), j_(j) {}

    template <class T, class... Extra>
    void operator()(const char* key, T& member, const Extra&... extra) {
        used_.insert(key);
        if (!j_.contains(key))
            fail(std::string("missing argument \"") + key + "\"");
        read(j_.at(key), key, member, extra...);
    }
    template <class T, class... Extra>
    void operator()(const char* key, std::optional<T>& member, const Extra&... extra) {
        used_.insert(key);
        member.reset();
        if (!j_.contains(key))
            return;
        T value{};
        read(j_.at(key), key, value, extra...);
        member = std::move(value);
    }

    //! The argument of row `o` of a settings command, by the row's kind; absent: none.
    std::optional<SettingValue> setting(const DeformOption& o) {
        switch (o.kind) {
            case OptionKind::Bool:
                return argument<bool>(o);
            case OptionKind::Int:
                return argument<int>(o);
            case OptionKind::Double:
                return argument<Real>(o);
            case OptionKind::Choice: {
                std::optional<SettingValue> v = argument<std::string>(o);
                if (v) {
                    if (const std::string e =
                            command_table::choice_error(o, std::get<std::string>(*v));
                        !e.empty())
                        fail(e);
                }
                return v;
            }
        }
        fail(quoted(o.argument) + " has no kind");
    }

    //! A misspelt argument must not be silently ignored.
    void reject_unused() const {
        for (const auto& [key, _] : j_.items()) {
            if (key != "type" && key != kFailedMember && !used_.count(key))
                fail("unknown argument \"" + key + "\"");
        }
    }

private:
    static std::string quoted(const char* key) { return std::string("\"") + key + "\""; }

    template <class T>
    std::optional<SettingValue> argument(const DeformOption& o) {
        std::optional<T> v;
        if (o.required) {
            v.emplace();
            (*this)(o.argument, *v);
        } else {
            (*this)(o.argument, v);
        }
        if (!v)
            return std::nullopt;
        return SettingValue(std::move(*v));
    }

    void read(const json& v, const char* key, int& out) const {
        // Range-checked before narrowing: 4294967296 is not vertex 0.
        try {
            out = json_int(v, key, INT_MIN, INT_MAX);
        } catch (const InvalidInputException& e) {
            fail(e.what());
        }
    }
    void read(const json& v, const char* key, bool& out) const {
        if (!v.is_boolean())
            fail(quoted(key) + " must be true or false");
        out = v.get<bool>();
    }
    void read(const json& v, const char* key, Real& out) const {
        if (!v.is_number())
            fail(quoted(key) + " must be a number");
        out = real(v);
        if (!std::isfinite(out.value))
            fail(quoted(key) + " must be finite");
    }
    void read(const json& v, const char* key, std::string& out) const {
        if (!v.is_string())
            fail(quoted(key) + " must be a string");
        out = v.get<std::string>();
    }
    template <class E>
    void read(const json& v, const char* key, Named<E>& out, const NameTable<E>& names) const {
        std::string name;
        read(v, key, name);
        for (const auto& [value, spelling] : names) {
            if (name == spelling) {
                out = Named<E>(value, spelling == name_in(names, value) ? nullptr : spelling);
                return;
            }
        }
        fail(quoted(key) + " must be one of " + name_list(names) + ", got \"" + name + "\"");
    }
    void read(const json& v, const char* key, Point& out) const { out = point(v, quoted(key)); }
    //! Vertex ids (their range is the mesh's: apply_command checks it).
    void read(const json& v, const char* key, std::vector<int>& out) const {
        if (!v.is_array())
            fail(quoted(key) + " must be an array of vertex ids");
        out.clear();
        out.reserve(v.size());
        for (const json& e : v) {
            if (!e.is_number_integer())
                fail(quoted(key) + " must hold integers");
            int id = 0;
            read(e, key, id);
            out.push_back(id);
        }
    }
    //! One point per vertex (move_anchors' positions).
    void read(const json& v, const char* key, std::vector<Point>& out, size_t count) const {
        if (!v.is_array() || v.size() != count) {
            fail(quoted(key) + " must hold one [x, y, z] per vertex (" + std::to_string(count) +
                 ")");
        }
        out.clear();
        for (size_t k = 0; k < v.size(); ++k)
            out.push_back(point(v[k], quoted(key) + "[" + std::to_string(k) + "]"));
    }
    void read(const json& v, const char* key, GroupRotation& out) const {
        if (!v.is_object())
            fail(quoted(key) + " must be {\"axis\": [x, y, z], \"degrees\": d}");
        Reader sub(v, type() + ": " + quoted(key));
        sub("axis", out.axis);
        sub("degrees", out.degrees);
        sub.reject_unused_of_object();
    }
    //! A number for all three components (the uniform scale) or a 3-vector.
    void read(const json& v, const char* key, std::variant<Real, Point>& out) const {
        if (v.is_number()) {
            Real k;
            read(v, key, k);
            out = k;
            return;
        }
        if (!v.is_array())
            fail(quoted(key) + " must be a number or [sx, sy, sz]");
        out = point(v, quoted(key));
    }
    void read(const json& v, const char* key, TransformGroupCommand::Matrix& out) const {
        if (!v.is_array() || v.size() != 3)
            fail(quoted(key) + " must be three rows [a0, a1, a2, c]");
        out.assign(3, {});
        for (int r = 0; r < 3; ++r) {
            if (!v[r].is_array() || v[r].size() != 4)
                fail(quoted(key) + " row " + std::to_string(r) + " must hold four numbers");
            for (int c = 0; c < 4; ++c) {
                if (!v[r][c].is_number() || !std::isfinite(v[r][c].get<double>()))
                    fail(quoted(key) + " must hold finite numbers");
                out[r][c] = real(v[r][c]);
            }
        }
    }

    //! `v` as a point; `what` names it in the message ("\"positions\"[3]").
    Point point(const json& v, const std::string& what) const {
        if (!v.is_array() || v.size() != 3)
            fail(what + " must be [x, y, z]");
        Point p;
        for (int k = 0; k < 3; ++k) {
            if (!v[k].is_number() || !std::isfinite(v[k].get<double>()))
                fail(what + " must hold three finite numbers");
            p[k] = real(v[k]);
        }
        return p;
    }
    static Real real(const json& v) {
        Real r(v.get<double>());
        if (v.is_number_unsigned()) {
            r.form = Real::Form::Unsigned;
            r.bits = v.get<std::uint64_t>();
        } else if (v.is_number_integer()) {
            r.form = Real::Form::Signed;
            r.bits = static_cast<std::uint64_t>(v.get<std::int64_t>());
        }
        return r;
    }
    //! The rotate object has no "type" or "failed" of its own.
    void reject_unused_of_object() const {
        for (const auto& [key, _] : j_.items()) {
            if (!used_.count(key))
                fail("unknown argument \"" + key + "\"");
        }
    }

    const json& j_;
    std::set<std::string, std::less<>> used_;
};

//! The command `type` names (a struct of type C), read from `j`.
template <class C>
Command read_command(const json& j, const std::string& type) {
    Reader r(j, type);
    if (j.contains(kFailedMember) && !j[kFailedMember].is_string())
        r.fail("\"failed\" must be a string (the reason the command's work failed)");
    C c;
    if constexpr (std::is_same_v<C, SettingsCommand>) {
        // A settings command's arguments are the rows that name it.
        for (const DeformOption* o : command_options(type)) {
            c.type = o->command;
            if (std::optional<SettingValue> v = r.setting(*o))
                c.arguments.push_back({o->id, std::move(*v)});
        }
    } else {
        command_table::for_each_field(r, c);
    }
    Command command = std::move(c);
    command_table::check_ranges(r, command);
    r.reject_unused();
    if (j.contains(kFailedMember))
        failed_reason(command) = j[kFailedMember].get<std::string>();
    return command;
}

//! The variant index of the command named `type`, or none.
std::optional<size_t> type_index(const std::string& type) {
    for (size_t i = 0; i < command_table::kTypeNames.size(); ++i) {
        if (command_table::kTypeNames[i] && type == command_table::kTypeNames[i])
            return i;
    }
    const auto& settings = settings_command_types();
    if (std::find(settings.begin(), settings.end(), type) != settings.end())
        return command_table::kSettingsIndex;
    return std::nullopt;
}

template <size_t... I>
Command read_indexed(size_t index, const json& j, const std::string& type,
                     std::index_sequence<I...>) {
    using Read = Command (*)(const json&, const std::string&);
    static constexpr Read readers[] = {&read_command<std::variant_alternative_t<I, Command>>...};
    return readers[index](j, type);
}

}  // namespace

Command command_from_json(const json& j) {
    if (!j.is_object() || !j.contains("type") || !j["type"].is_string()) {
        throw InvalidInputException("apply_command: a command must be an object with a \"type\"");
    }
    const std::string& type = j["type"].get_ref<const std::string&>();
    const std::optional<size_t> index = type_index(type);
    if (!index)
        throw InvalidInputException("apply_command: unknown command type \"" + type + "\"");
    return read_indexed(*index, j, type, std::make_index_sequence<std::variant_size_v<Command>>());
}

CameraState camera_from_json(const json& j) {
    if (!j.is_object())
        throw InvalidInputException("camera: must be an object");
    // The session's camera object: read as the camera command reads its arguments (other keys
    // are not refused here).
    Reader r(j, "camera");
    Command command = CameraCommand{};
    CameraCommand& c = std::get<CameraCommand>(command);
    command_table::for_each_field(r, c);
    command_table::check_ranges(r, command);
    CameraState s;
    apply_camera(c, s);
    return s;
}

}  // namespace lapedit
