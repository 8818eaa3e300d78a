#include "engine/edit/command_checks.h"

#include <algorithm>
#include <cmath>
#include <string_view>
#include <utility>

#include "engine/edit/command_table.h"
#include "engine/edit/editing_methods.h"
#include "engine/geometry/core/exceptions.h"

namespace lapedit::command_table {

namespace {

// ---- the checks that need neither mesh nor document ------------------------------------------

template <class C>
void check(const CommandFault&, const C&) {}

//! The numbers against their rows' ranges (after every argument is read, as the other
//! commands' checks).
void check(const CommandFault& r, const SettingsCommand& c) {
    for (const SettingArgument& a : c.arguments) {
        const DeformOption& o = deform_option(a.option);
        if (const int* i = std::get_if<int>(&a.value))
            check_setting(o.name, *i, r.type());
        else if (const Real* x = std::get_if<Real>(&a.value))
            check_setting(o.name, x->value, r.type());
    }
}
void check(const CommandFault& r, const MembraneCommand& c) {
    if (c.count && *c.count < 1)
        r.fail("\"count\" must be at least 1");
    // The sampler takes an unsigned seed: a negative one would wrap to another seed.
    if (c.seed && *c.seed < 0)
        r.fail("\"seed\" must not be negative");
    if (c.center && !c.radius)
        r.fail("missing argument \"radius\"");
    if (!c.center && c.radius)
        r.fail("unknown argument \"radius\"");  // a radius is only a disk's, with "center"
    if (c.radius && !(*c.radius > 0))
        r.fail("\"radius\" must be positive");
}
void check(const CommandFault& r, const ParameterizeCommand& c) {
    if (c.edge) {
        if (c.edge->size() != 2)
            r.fail("\"edge\" must be [v1, v2]");
        // As `lap -param_edge`: the cut edge belongs to the square cut only.
        if (c.method.value != ParameterizationMethod::SquareCut)
            r.fail("\"edge\" is for the square_cut method");
    }
}
void check(const CommandFault& r, const ShowFieldCommand& c) {
    if (c.percentile && (*c.percentile < 0 || *c.percentile >= 50))
        r.fail("\"percentile\" must be in [0, 50)");
}
void check(const CommandFault& r, const CameraCommand& c) {
    if (c.distance && !(*c.distance > 0))
        r.fail("\"distance\" must be positive");
    if (c.fov && !(*c.fov > 1 && *c.fov < 179))
        r.fail("\"fov\" must be in (1, 179) degrees");
}
//! "." names the folder itself; a NUL would cut the name short where the file is made.
bool plain_file_name(const std::string& name) {
    return !(name.empty() || name == "." || name.find('/') != std::string::npos ||
             name.find("..") != std::string::npos || name.find('\0') != std::string::npos ||
             name.find('\\') != std::string::npos);
}
void check(const CommandFault& r, const ScreenshotCommand& c) {
    if (!plain_file_name(c.name) || c.name.size() > 255) {
        r.fail(
            "\"name\" must be a plain file name (no '/', '\\', \"..\" or NUL, not \".\", at "
            "most 255 bytes)");
    }
    // An earlier screenshot of the session drawn to this one's left (replay checks it exists).
    if (c.beside && (!plain_file_name(*c.beside) || *c.beside == c.name))
        r.fail("\"beside\" must name an earlier screenshot of the session");
    const std::pair<const char*, const std::optional<int>*> sizes[] = {{"width", &c.width},
                                                                       {"height", &c.height}};
    for (const auto& [key, value] : sizes) {
        if (*value && (**value < 16 || **value > 8192))
            r.fail(std::string("\"") + key + "\" must be in [16, 8192]");
    }
}
//! `ids` without duplicates; empty only when `allow_empty` (selections).
void check_distinct(const CommandFault& r, const char* key, const std::vector<int>& ids,
                    bool allow_empty) {
    if (ids.empty() && !allow_empty)
        r.fail(std::string("\"") + key + "\" must not be empty");
    std::vector<int> sorted = ids;
    std::sort(sorted.begin(), sorted.end());
    const auto dup = std::adjacent_find(sorted.begin(), sorted.end());
    if (dup != sorted.end())
        r.fail(std::string("\"") + key + "\": vertex " + std::to_string(*dup) + " is listed twice");
}
void check(const CommandFault& r, const AddGroupCommand& c) {
    check_distinct(r, "vertices", c.vertices, false);
}
void check(const CommandFault& r, const MoveAnchorsCommand& c) {
    check_distinct(r, "vertices", c.vertices, false);
}
void check(const CommandFault& r, const SelectCommand& c) {
    check_distinct(r, "vertices", c.vertices, true);
}
void check(const CommandFault& r, const TransformGroupCommand& c) {
    const bool parts = c.translate || c.rotate || c.scale || c.pivot;
    if (c.matrix && parts)
        r.fail("give either \"matrix\" or translate/rotate/scale/pivot, not both");
    if (!c.matrix && !parts)
        r.fail("missing \"matrix\" or one of translate, rotate, scale");
    if (c.rotate && !(to_vector(c.rotate->axis).norm() > 1e-12))
        r.fail("\"rotate\": the axis must not be zero");
    if (c.scale) {
        const bool zero = std::visit(
            [](const auto& s) {
                if constexpr (std::is_same_v<std::decay_t<decltype(s)>, Real>)
                    return s.value == 0;
                else
                    return s[0].value == 0 || s[1].value == 0 || s[2].value == 0;
            },
            *c.scale);
        if (zero)
            r.fail("\"scale\" must not be zero");
    }
}
void check(const CommandFault& r, const SetGroupCommand& c) {
    if (c.colour) {
        const Vector3d v = to_vector(*c.colour);
        if ((v.array() < 0).any() || (v.array() > 1).any())
            r.fail("\"colour\" components must be in [0, 1]");
    }
}

// ---- a struct's checks (a command built by a front end, not read) ---------------------------

//! What command_from_json's reading checks of a value that a struct can still get wrong: a
//! number that is not finite, a list of the wrong length, a name the option does not know.
class Validator {
public:
    explicit Validator(const CommandFault& r) : r_(r) {}

    template <class T, class... Extra>
    void operator()(const char* key, const T& member, const Extra&... extra) const {
        check(key, member, extra...);
    }

private:
    static std::string quoted(const char* key) { return std::string("\"") + key + "\""; }

    template <class T, class... Extra>
    void check(const char*, const T&, const Extra&...) const {}
    template <class T, class... Extra>
    void check(const char* key, const std::optional<T>& v, const Extra&... extra) const {
        if (v)
            check(key, *v, extra...);
    }
    void check(const char* key, const Real& v) const {
        if (!std::isfinite(v.value))
            r_.fail(quoted(key) + " must be finite");
    }
    void check(const char* key, const Point& p) const {
        for (const Real& x : p) {
            if (!std::isfinite(x.value))
                r_.fail(quoted(key) + " must hold three finite numbers");
        }
    }
    void check(const char* key, const std::vector<Point>& v, size_t count) const {
        if (v.size() != count) {
            r_.fail(quoted(key) + " must hold one [x, y, z] per vertex (" + std::to_string(count) +
                    ")");
        }
        for (const Point& p : v)
            check(key, p);
    }
    void check(const char* key, const TransformGroupCommand::Matrix& m) const {
        if (m.size() != 3)
            r_.fail(quoted(key) + " must be three rows [a0, a1, a2, c]");
        for (const auto& row : m) {
            for (const Real& x : row) {
                if (!std::isfinite(x.value))
                    r_.fail(quoted(key) + " must hold finite numbers");
            }
        }
    }
    void check(const char* key, const GroupRotation& g) const {
        check(key, g.axis);
        check(key, g.degrees);
    }
    void check(const char* key, const std::variant<Real, Point>& v) const {
        std::visit([&](const auto& x) { check(key, x); }, v);
    }
    void check(const char* key, const SettingValue& v) const {
        if (const Real* x = std::get_if<Real>(&v))
            check(key, *x);
    }
    //! A value of the enum's table, under one of its spellings.
    template <class E>
    void check(const char* key, const Named<E>& v, const NameTable<E>& names) const {
        const bool known = std::any_of(names.begin(), names.end(), [&](const auto& row) {
            return row.first == v.value && (!v.name || std::string_view(v.name) == row.second);
        });
        if (!known) {
            r_.fail(quoted(key) + " must be one of " + name_list(names) + ", got \"" +
                    (v.name ? v.name : name_in(names, v.value)) + "\"");
        }
    }

    const CommandFault& r_;
};

//! A settings command's arguments: each a row of its command, of the row's kind (a known name
//! for a choice), every required one present.
void check_arguments(const CommandFault& r, const SettingsCommand& c) {
    const std::vector<const DeformOption*> rows = command_options(c.type ? c.type : "");
    for (const SettingArgument& a : c.arguments) {
        const DeformOption& o = deform_option(a.option);
        if (std::find(rows.begin(), rows.end(), &o) == rows.end())
            r.fail(std::string("unknown argument \"") + o.argument + "\"");
        const std::string quoted = std::string("\"") + o.argument + "\"";
        const bool is_real = std::holds_alternative<Real>(a.value) ||
                             std::holds_alternative<int>(a.value);  // an int is a number too
        switch (o.kind) {
            case OptionKind::Bool:
                if (!std::holds_alternative<bool>(a.value))
                    r.fail(quoted + " must be true or false");
                break;
            case OptionKind::Int:
                if (!std::holds_alternative<int>(a.value))
                    r.fail(quoted + " must be an integer");
                break;
            case OptionKind::Double:
                if (!is_real)
                    r.fail(quoted + " must be a number");
                break;
            case OptionKind::Choice: {
                const std::string* name = std::get_if<std::string>(&a.value);
                if (!name)
                    r.fail(quoted + " must be a string");
                if (const std::string e = choice_error(o, *name); !e.empty())
                    r.fail(e);
                break;
            }
        }
    }
    for (const DeformOption* o : rows) {
        const bool given = std::any_of(c.arguments.begin(), c.arguments.end(),
                                       [&](const SettingArgument& a) { return a.option == o->id; });
        if (o->required && !given)
            r.fail(std::string("missing argument \"") + o->argument + "\"");
    }
}

}  // namespace

void CommandFault::fail(const std::string& what) const {
    throw InvalidInputException(type_ + ": " + what);
}

void check_ranges(const CommandFault& fault, const Command& command) {
    std::visit([&](const auto& c) { check(fault, c); }, command);
}

std::string choice_error(const DeformOption& o, const std::string& name) {
    DeformSettings probe;
    try {
        o.set(probe, name);
        return "";
    } catch (const InvalidInputException&) {
        std::string list;
        for (const std::string& n : o.choices())
            list += (list.empty() ? "" : ", ") + n;
        return std::string("\"") + o.argument + "\" must be one of " + list + ", got \"" + name +
               "\"";
    }
}

}  // namespace lapedit::command_table

namespace lapedit {

void check_command(const Command& command) {
    using namespace command_table;
    const CommandFault fault(command_type(command));
    std::visit(
        [&](const auto& c) {
            if constexpr (std::is_same_v<std::decay_t<decltype(c)>, SettingsCommand>)
                check_arguments(fault, c);
            const Validator v(fault);
            for_each_field(v, c);
        },
        command);
    check_ranges(fault, command);
}

}  // namespace lapedit
