#include "engine/edit/command_types.h"

#include <algorithm>
#include <climits>
#include <cmath>
#include <set>
#include <utility>

#include "engine/edit/commands.h"
#include "engine/edit/editing_methods.h"
#include "engine/edit/persistence/json_read.h"
#include "engine/geometry/core/exceptions.h"

namespace lapedit {

using nlohmann::json;

namespace {

// ---- the table: each command's fields, in the order they are read -------------------------
// `f(key, member, extra...)` names one field; Reader, Writer and Sizer below give it meaning.
// A std::optional member is an optional argument. Checks that need no mesh and no document
// (ranges, sizes, exclusive arguments) are each command's `check` below; the ones that do are
// apply_command's (engine/edit/commands.cpp).

const NameTable<bool>& view_mode_names() {
    static const NameTable<bool> t = {{false, "3d"}, {true, "uv"}};
    return t;
}
const NameTable<bool>& shading_names() {
    static const NameTable<bool> t = {{false, "smooth"}, {true, "flat"}};
    return t;
}

template <class F>
void fields(F& f, AddAnchorCommand& c) {
    f("vertex", c.vertex);
    f("kind", c.kind, anchor_kind_names());
    f("position", c.position);
}
template <class F>
void fields(F& f, MoveAnchorCommand& c) {
    f("vertex", c.vertex);
    f("position", c.position);
}
template <class F>
void fields(F& f, RemoveAnchorCommand& c) {
    f("vertex", c.vertex);
}
template <class F>
void fields(F&, ClearAnchorsCommand&) {}
//! Written and sized through its arguments' rows; read by read_command<SettingsCommand>.
template <class F>
void fields(F& f, SettingsCommand& c) {
    for (SettingArgument& a : c.arguments)
        f(deform_option(a.option).argument, a.value);
}
template <class F>
void fields(F&, UpdateCommand&) {}
template <class F>
void fields(F&, ResetCommand&) {}
template <class F>
void fields(F& f, RoiSetCommand& c) {
    f("vertices", c.vertices);
}
template <class F>
void fields(F& f, RoiPaintCommand& c) {
    f("vertices", c.vertices);
    f("erase", c.erase);
}
template <class F>
void fields(F&, ClearRoiCommand&) {}
template <class F>
void fields(F& f, PaintFunctionCommand& c) {
    f("vertices", c.vertices);
    f("value", c.value);
}
template <class F>
void fields(F&, ClearFunctionCommand&) {}
template <class F>
void fields(F& f, MembraneCommand& c) {
    f("count", c.count);
    f("seed", c.seed);
    f("center", c.center);
    f("radius", c.radius);
}
template <class F>
void fields(F& f, ParameterizeCommand& c) {
    f("method", c.method, parameterization_method_names());
    f("vertex", c.vertex);
    f("edge", c.edge);
    f("boundary", c.boundary, boundary_shape_names());
}
template <class F>
void fields(F& f, ShowFieldCommand& c) {
    f("field", c.field, field_kind_names());
    f("index", c.index);
    f("colormap", c.colormap, colormap_names());
    f("range", c.range, range_mode_names());
    f("percentile", c.percentile);
    f("min", c.min);
    f("max", c.max);
    f("interpolate", c.interpolate);
}
template <class F>
void fields(F& f, SetViewCommand& c) {
    f("mode", c.mode, view_mode_names());
    f("checker", c.checker);
    f("wireframe", c.wireframe);
    f("shading", c.shading, shading_names());
}
template <class F>
void fields(F& f, CameraCommand& c) {
    f("target", c.target);
    f("distance", c.distance);
    f("yaw", c.yaw);
    f("pitch", c.pitch);
    f("roll", c.roll);
    f("fov", c.fov);
}
template <class F>
void fields(F& f, ScreenshotCommand& c) {
    f("name", c.name);
    f("beside", c.beside);
    f("width", c.width);
    f("height", c.height);
}
template <class F>
void fields(F& f, AddGroupCommand& c) {
    f("vertices", c.vertices);
    f("kind", c.kind, anchor_kind_names());
    f("name", c.name);
    f("matrix", c.matrix);
}
template <class F>
void fields(F& f, TransformGroupCommand& c) {
    f("group", c.group);
    f("matrix", c.matrix);
    f("translate", c.translate);
    f("rotate", c.rotate);
    f("scale", c.scale);
    f("pivot", c.pivot);
}
template <class F>
void fields(F& f, RemoveGroupCommand& c) {
    f("group", c.group);
}
template <class F>
void fields(F& f, SetGroupCommand& c) {
    f("group", c.group);
    f("name", c.name);
    f("colour", c.colour);
    f("shown", c.shown);
    f("kind", c.kind, anchor_kind_names());
}
template <class F>
void fields(F& f, SetAnchorCommand& c) {
    f("vertex", c.vertex);
    f("kind", c.kind, anchor_kind_names());
}
template <class F>
void fields(F& f, MoveAnchorsCommand& c) {
    f("vertices", c.vertices);
    f("positions", c.positions, c.vertices.size());
}
template <class F>
void fields(F& f, SelectCommand& c) {
    f("vertices", c.vertices);
}
template <class F>
void fields(F&, ApplyShapeAsRestCommand&) {}

//! The JSON names, in the variant's order; the settings commands' (null) are the option
//! table's (settings_command_types()).
const char* const kTypeNames[] = {"add_anchor",     "move_anchor",
                                  "remove_anchor",  "clear_anchors",
                                  nullptr,          "update",
                                  "reset",          "roi_set",
                                  "roi_paint",      "clear_roi",
                                  "paint_function", "clear_function",
                                  "membrane",       "parameterize",
                                  "show_field",     "set_view",
                                  "camera",         "screenshot",
                                  "add_group",      "transform_group",
                                  "remove_group",   "set_group",
                                  "set_anchor",     "move_anchors",
                                  "select",         "apply_shape_as_rest"};
static_assert(std::size(kTypeNames) == std::variant_size_v<Command>);
constexpr size_t kSettingsIndex = 4;
static_assert(std::is_same_v<std::variant_alternative_t<kSettingsIndex, Command>, SettingsCommand>);

// ---- reading ---------------------------------------------------------------------------------

//! Why `name` is not a choice of option `o` ("" if it is one: a canonical name or an old
//! spelling).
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

//! Reads the fields of one command from its JSON object, with messages that name the command
//! type and the argument.
class Reader {
public:
    Reader(const json& j, std::string type) : j_(j), type_(std::move(type)) {}

    [[noreturn]] void fail(const std::string& what) const {
        throw InvalidInputException(type_ + ": " + what);
    }
    const std::string& type() const { return type_; }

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
                    if (const std::string e = choice_error(o, std::get<std::string>(*v));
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
        Reader sub(v, type_ + ": " + quoted(key));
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
    std::string type_;
    std::set<std::string, std::less<>> used_;
};

// ---- the checks that need neither mesh nor document ------------------------------------------

template <class C>
void check(const Reader&, const C&) {}

//! The numbers against their rows' ranges (after every argument is read, as the other
//! commands' checks).
void check(const Reader& r, const SettingsCommand& c) {
    for (const SettingArgument& a : c.arguments) {
        const DeformOption& o = deform_option(a.option);
        if (const int* i = std::get_if<int>(&a.value))
            check_setting(o.name, *i, r.type());
        else if (const Real* x = std::get_if<Real>(&a.value))
            check_setting(o.name, x->value, r.type());
    }
}
void check(const Reader& r, const MembraneCommand& c) {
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
void check(const Reader& r, const ParameterizeCommand& c) {
    if (c.edge) {
        if (c.edge->size() != 2)
            r.fail("\"edge\" must be [v1, v2]");
        // As `lap -param_edge`: the cut edge belongs to the square cut only.
        if (c.method.value != ParameterizationMethod::SquareCut)
            r.fail("\"edge\" is for the square_cut method");
    }
}
void check(const Reader& r, const ShowFieldCommand& c) {
    if (c.percentile && (*c.percentile < 0 || *c.percentile >= 50))
        r.fail("\"percentile\" must be in [0, 50)");
}
void check(const Reader& r, const CameraCommand& c) {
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
void check(const Reader& r, const ScreenshotCommand& c) {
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
void check_distinct(const Reader& r, const char* key, const std::vector<int>& ids,
                    bool allow_empty) {
    if (ids.empty() && !allow_empty)
        r.fail(std::string("\"") + key + "\" must not be empty");
    std::vector<int> sorted = ids;
    std::sort(sorted.begin(), sorted.end());
    const auto dup = std::adjacent_find(sorted.begin(), sorted.end());
    if (dup != sorted.end())
        r.fail(std::string("\"") + key + "\": vertex " + std::to_string(*dup) + " is listed twice");
}
void check(const Reader& r, const AddGroupCommand& c) {
    check_distinct(r, "vertices", c.vertices, false);
}
void check(const Reader& r, const MoveAnchorsCommand& c) {
    check_distinct(r, "vertices", c.vertices, false);
}
void check(const Reader& r, const SelectCommand& c) {
    check_distinct(r, "vertices", c.vertices, true);
}
void check(const Reader& r, const TransformGroupCommand& c) {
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
void check(const Reader& r, const SetGroupCommand& c) {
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
    explicit Validator(const Reader& r) : r_(r) {}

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

    const Reader& r_;
};

//! A settings command's arguments: each a row of its command, of the row's kind (a known name
//! for a choice), every required one present.
void check_arguments(const Reader& r, const SettingsCommand& c) {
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

// ---- writing ---------------------------------------------------------------------------------

class Writer {
public:
    explicit Writer(json& j) : j_(j) {}

    template <class T, class... Extra>
    void operator()(const char* key, const T& member, const Extra&... extra) {
        j_[key] = write(member, extra...);
    }
    template <class T, class... Extra>
    void operator()(const char* key, const std::optional<T>& member, const Extra&... extra) {
        if (member)
            j_[key] = write(*member, extra...);
    }

private:
    static json write(int v) { return v; }
    static json write(bool v) { return v; }
    static json write(const std::string& v) { return v; }
    static json write(const Real& v) {
        switch (v.form) {
            case Real::Form::Signed:
                return static_cast<std::int64_t>(v.bits);
            case Real::Form::Unsigned:
                return v.bits;
            case Real::Form::Float:
                break;
        }
        return v.value;
    }
    template <class E>
    static json write(const Named<E>& v, const NameTable<E>& names) {
        return v.name ? v.name : name_in(names, v.value);
    }
    template <class T, size_t N>
    static json write(const std::array<T, N>& a) {
        json out = json::array();
        for (const T& e : a)
            out.push_back(write(e));
        return out;
    }
    static json write(const std::vector<int>& v) { return v; }
    static json write(const TransformGroupCommand::Matrix& m) {
        json out = json::array();
        for (const auto& row : m)
            out.push_back(write(row));
        return out;
    }
    static json write(const std::vector<Point>& v, size_t) {
        json out = json::array();
        for (const Point& p : v)
            out.push_back(write(p));
        return out;
    }
    static json write(const GroupRotation& r) {
        return {{"axis", write(r.axis)}, {"degrees", write(r.degrees)}};
    }
    static json write(const std::variant<Real, Point>& s) {
        return std::visit([](const auto& v) { return write(v); }, s);
    }
    static json write(const SettingValue& v) {
        return std::visit([](const auto& x) { return write(x); }, v);
    }

    json& j_;
};

// ---- memory ----------------------------------------------------------------------------------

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

template <class C>
Command read_command(const json& j, const std::string& type) {
    Reader r(j, type);
    if (j.contains(kFailedMember) && !j[kFailedMember].is_string())
        r.fail("\"failed\" must be a string (the reason the command's work failed)");
    C c;
    fields(r, c);
    check(r, c);
    r.reject_unused();
    if (j.contains(kFailedMember))
        c.failed = j[kFailedMember].get<std::string>();
    return c;
}

//! A settings command: its arguments are the rows that name it.
template <>
Command read_command<SettingsCommand>(const json& j, const std::string& type) {
    Reader r(j, type);
    if (j.contains(kFailedMember) && !j[kFailedMember].is_string())
        r.fail("\"failed\" must be a string (the reason the command's work failed)");
    SettingsCommand c;
    for (const DeformOption* o : command_options(type)) {
        c.type = o->command;
        if (std::optional<SettingValue> v = r.setting(*o))
            c.arguments.push_back({o->id, std::move(*v)});
    }
    check(r, c);
    r.reject_unused();
    if (j.contains(kFailedMember))
        c.failed = j[kFailedMember].get<std::string>();
    return c;
}

//! The variant index of the command named `type`, or none.
std::optional<size_t> type_index(const std::string& type) {
    for (size_t i = 0; i < std::size(kTypeNames); ++i) {
        if (kTypeNames[i] && type == kTypeNames[i])
            return i;
    }
    const auto& settings = settings_command_types();
    if (std::find(settings.begin(), settings.end(), type) != settings.end())
        return kSettingsIndex;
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
        for (const char* name : kTypeNames) {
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
    static const std::vector<std::string> by_index(std::begin(kTypeNames),
                                                   std::begin(kTypeNames) + kSettingsIndex);
    static const std::vector<std::string> after(std::begin(kTypeNames) + kSettingsIndex + 1,
                                                std::end(kTypeNames));
    if (const SettingsCommand* s = std::get_if<SettingsCommand>(&command)) {
        for (const std::string& name : settings_command_types()) {
            if (s->type && name == s->type)
                return name;
        }
        throw InvalidInputException(std::string("command_type: \"") +
                                    (s->type ? s->type : "(null)") +
                                    "\" is not a settings command");
    }
    const size_t i = command.index();
    return i < kSettingsIndex ? by_index[i] : after[i - kSettingsIndex - 1];
}

const FailedReason& failed_reason(const Command& command) {
    return std::visit([](const auto& c) -> const FailedReason& { return c.failed; }, command);
}

FailedReason& failed_reason(Command& command) {
    return std::visit([](auto& c) -> FailedReason& { return c.failed; }, command);
}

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

json command_to_json(const Command& command) {
    json j = json::object();
    j["type"] = command_type(command);
    std::visit(
        [&](const auto& c) {
            Writer w(j);
            // The table's fields take members by reference; writing only reads them.
            fields(w, const_cast<std::decay_t<decltype(c)>&>(c));
            if (c.failed)
                j[kFailedMember] = *c.failed;
        },
        command);
    return j;
}

size_t command_bytes(const Command& command) {
    return std::visit(
        [](const auto& c) {
            Sizer s;
            fields(s, const_cast<std::decay_t<decltype(c)>&>(c));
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

void check_command(const Command& command) {
    static const json none = json::object();
    const Reader r(none, command_type(command));
    std::visit(
        [&](const auto& c) {
            using C = std::decay_t<decltype(c)>;
            if constexpr (std::is_same_v<C, SettingsCommand>)
                check_arguments(r, c);
            const Validator v(r);
            fields(v, const_cast<C&>(c));
            check(r, c);
        },
        command);
}

CameraCommand camera_command(const CameraState& s) {
    return {.target = to_point(s.target),
            .distance = Real(s.distance),
            .yaw = Real(s.yaw),
            .pitch = Real(s.pitch),
            .roll = Real(s.roll),
            .fov = Real(s.fov)};
}

CameraState camera_from_json(const json& j) {
    if (!j.is_object())
        throw InvalidInputException("camera: must be an object");
    // The session's camera object: read as the camera command reads its arguments (other keys
    // are not refused here, as before this table existed).
    Reader r(j, "camera");
    CameraCommand c;
    fields(r, c);
    check(r, c);
    CameraState s;
    apply_camera(c, s);
    return s;
}

}  // namespace lapedit
