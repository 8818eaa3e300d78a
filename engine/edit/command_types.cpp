#include "engine/edit/command_types.h"

#include <string>
#include <utility>

#include "engine/edit/command_table.h"
#include "engine/geometry/core/exceptions.h"

// The command structs' helpers; reading is command_read.cpp, the checks command_checks.cpp,
// writing command_write.cpp, the table of fields command_table.h.

namespace lapedit {

namespace {

//! The heap bytes of a command's fields (the struct itself is the variant's sizeof).
class Sizer {
public:
    template <class T, class... Extra>
    void operator()(const char*, const T& member, const Extra&...) {
        bytes += heap(member);
    }
    size_t bytes = 0;

private:
    template <class T>
    static size_t heap(const T&) {
        return 0;
    }
    template <class T>
    static size_t heap(const std::optional<T>& v) {
        return v ? heap(*v) : 0;
    }
    static size_t heap(const std::string& s) { return s.capacity(); }
    template <class T>
    static size_t heap(const std::vector<T>& v) {
        return v.capacity() * sizeof(T);
    }
    static size_t heap(const SettingValue& v) {
        const std::string* s = std::get_if<std::string>(&v);
        return s ? s->capacity() : 0;
    }
};

}  // namespace

Vector3d to_vector(const Point& p) {
    return {p[0].value, p[1].value, p[2].value};
}

Point to_point(const Vector3d& v) {
    return {Real(v.x()), Real(v.y()), Real(v.z())};
}

std::vector<std::array<Real, 4>> to_rows(const Affine34d& m) {
    std::vector<std::array<Real, 4>> rows(3);
    for (int r = 0; r < 3; ++r)
        rows[r] = {Real(m(r, 0)), Real(m(r, 1)), Real(m(r, 2)), Real(m(r, 3))};
    return rows;
}

const std::vector<std::string>& command_types() {
    static const std::vector<std::string> names = [] {
        std::vector<std::string> out;
        for (const char* name : command_table::kTypeNames) {
            if (name)
                out.emplace_back(name);
            else
                out.insert(out.end(), settings_command_types().begin(),
                           settings_command_types().end());
        }
        return out;
    }();
    return names;
}

const std::string& command_type(const Command& command) {
    using command_table::kTypeNames;
    // By the variant's index; SettingsCommand's place is empty, its names are the option rows'.
    static const std::vector<std::string> by_index = [] {
        std::vector<std::string> out;
        for (const char* name : kTypeNames)
            out.emplace_back(name ? name : "");
        return out;
    }();
    if (const SettingsCommand* s = std::get_if<SettingsCommand>(&command)) {
        for (const std::string& name : settings_command_types()) {
            if (s->type && name == s->type)
                return name;
        }
        throw InvalidInputException(std::string("command_type: \"") +
                                    (s->type ? s->type : "(null)") +
                                    "\" is not a settings command");
    }
    return by_index[command.index()];
}

const FailedReason& failed_reason(const Command& command) {
    return std::visit([](const auto& c) -> const FailedReason& { return c.failed; }, command);
}

FailedReason& failed_reason(Command& command) {
    return std::visit([](auto& c) -> FailedReason& { return c.failed; }, command);
}

size_t command_bytes(const Command& command) {
    return std::visit(
        [](const auto& c) {
            Sizer s;
            command_table::for_each_field(s, c);
            if (c.failed)
                s.bytes += c.failed->capacity();
            if constexpr (std::is_same_v<std::decay_t<decltype(c)>, SettingsCommand>)
                s.bytes += c.arguments.capacity() * sizeof(SettingArgument);
            return sizeof(Command) + s.bytes;
        },
        command);
}

SettingsCommand option_command(const DeformSettings& next, DeformOptionId id) {
    SettingsCommand c;
    c.type = deform_option(id).command;
    for (const DeformOption* o : command_options(c.type)) {
        if (std::optional<SettingValue> v = setting_value(o->get(next)))
            c.arguments.push_back({o->id, std::move(*v)});
    }
    return c;
}

SettingsCommand setting_command(DeformOptionId id, const OptionValue& value) {
    const DeformOption& o = deform_option(id);
    SettingsCommand c{.type = o.command};
    if (std::optional<SettingValue> v = setting_value(value))
        c.arguments.push_back({id, std::move(*v)});
    return c;
}

OptionValue option_value(const SettingValue& value) {
    return std::visit(
        [](const auto& v) -> OptionValue {
            if constexpr (std::is_same_v<std::decay_t<decltype(v)>, Real>)
                return v.value;
            else
                return v;
        },
        value);
}

std::optional<SettingValue> setting_value(const OptionValue& value) {
    return std::visit(
        [](const auto& v) -> std::optional<SettingValue> {
            using T = std::decay_t<decltype(v)>;
            if constexpr (std::is_same_v<T, std::monostate>)
                return std::nullopt;
            else if constexpr (std::is_same_v<T, double>)
                return SettingValue(Real(v));
            else
                return SettingValue(v);
        },
        value);
}

void apply_camera(const CameraCommand& c, CameraState& s) {
    if (c.target || c.distance)
        s.fitted = true;
    if (c.target)
        s.target = to_vector(*c.target);
    const std::pair<const std::optional<Real>*, double*> angles[] = {{&c.distance, &s.distance},
                                                                     {&c.yaw, &s.yaw},
                                                                     {&c.pitch, &s.pitch},
                                                                     {&c.roll, &s.roll},
                                                                     {&c.fov, &s.fov}};
    for (const auto& [given, member] : angles) {
        if (*given)
            *member = (*given)->value;
    }
}

CameraCommand camera_command(const CameraState& s) {
    return {.target = to_point(s.target),
            .distance = Real(s.distance),
            .yaw = Real(s.yaw),
            .pitch = Real(s.pitch),
            .roll = Real(s.roll),
            .fov = Real(s.fov)};
}

}  // namespace lapedit
