#include "engine/edit/deform_options.h"

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdio>
#include <functional>
#include <optional>
#include <type_traits>

#include <nlohmann/json.hpp>

#include "engine/edit/editing_methods.h"
#include "engine/edit/persistence/json_read.h"
#include "engine/geometry/core/exceptions.h"
#include "engine/geometry/deform/arap.h"

namespace lapedit {

using nlohmann::json;

namespace {

// ---- bindings: a DeformSettings member (and a StructureOptions field) as the table's values -----

template <class T>
struct IsOptional : std::false_type {};
template <class T>
struct IsOptional<std::optional<T>> : std::true_type {};

template <auto Member>
using MemberType = std::remove_cvref_t<decltype(std::declval<DeformSettings>().*Member)>;

[[noreturn]] void wrong_kind(const char* what) {
    throw InvalidInputException(std::string("deform_options: the value is not ") + what);
}

// Flags, numbers and optional numbers.
template <auto Member>
OptionValue get_plain(const DeformSettings& s) {
    using T = MemberType<Member>;
    if constexpr (IsOptional<T>::value) {
        if (!(s.*Member))
            return std::monostate{};
        return *(s.*Member);
    } else {
        return s.*Member;
    }
}

template <auto Member>
void set_plain(DeformSettings& s, const OptionValue& v) {
    using T = MemberType<Member>;
    if constexpr (IsOptional<T>::value) {
        if (std::holds_alternative<std::monostate>(v)) {
            (s.*Member).reset();
            return;
        }
        using U = typename T::value_type;
        if (const U* x = std::get_if<U>(&v))
            s.*Member = *x;
        else
            wrong_kind("a number");
    } else {
        if (const T* x = std::get_if<T>(&v))
            s.*Member = *x;
        else if constexpr (std::is_same_v<T, double>) {
            if (const int* i = std::get_if<int>(&v))
                s.*Member = *i;
            else
                wrong_kind("a number");
        } else {
            wrong_kind(std::is_same_v<T, bool> ? "true or false" : "a whole number");
        }
    }
}

// Choices, by the enum's one name table (enum_names.h).
template <auto Member, auto Names>
OptionValue get_choice(const DeformSettings& s) {
    return std::string(name_in(Names(), s.*Member));
}

template <auto Member, auto Names>
void set_choice(DeformSettings& s, const OptionValue& v) {
    const std::string* name = std::get_if<std::string>(&v);
    if (!name)
        wrong_kind("a name");
    const auto value = find_name(Names(), *name);
    if (!value) {
        throw InvalidInputException("deform_options: unknown name \"" + *name + "\" (" +
                                    name_list(Names()) + ")");
    }
    s.*Member = *value;
}

template <auto Names>
std::vector<std::string> choice_names() {
    std::vector<std::string> out;
    for (const auto& [value, name] : Names()) {
        if (std::find(out.begin(), out.end(), name_in(Names(), value)) == out.end())
            out.push_back(name_in(Names(), value));
    }
    return out;
}

// A STRUCTURE option's field in StructureOptions: an unset optional setting takes the default
// of the method that reads it.
template <auto Member, auto Field>
void to_key(const DeformSettings& s, double method_default, StructureOptions& key) {
    if constexpr (IsOptional<MemberType<Member>>::value)
        key.*Field = (s.*Member).value_or(method_default);
    else
        key.*Field = s.*Member;
}

template <auto Field>
std::size_t key_hash(const StructureOptions& key) {
    using T = std::remove_cvref_t<decltype(key.*Field)>;
    if constexpr (std::is_enum_v<T>)
        return std::hash<int>()(static_cast<int>(key.*Field));
    else
        return std::hash<T>()(key.*Field);
}

const NameTable<Weights>& weights_table() {
    return weights_names();
}
const NameTable<PolygonOperator>& polygons_table() {
    return polygon_operator_names();
}
const NameTable<DeformationMethod>& method_table() {
    return deformation_method_names();
}

std::vector<std::string> method_labels() {
    std::vector<std::string> out;
    for (const MethodFamily& f : method_families())
        out.push_back(f.label);
    return out;
}

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

}  // namespace

// ---- the table ----------------------------------------------------------------------------------

const std::vector<DeformOption>& deform_options() {
    using S = DeformSettings;
    using K = StructureOptions;
    static const std::vector<DeformOption> table = {
        {.id = DeformOptionId::Weights,
         .name = "weights",
         .kind = OptionKind::Choice,
         .effect = OptionEffect::Structure,
         .choices = choice_names<weights_table>,
         .get = get_choice<&S::weights, weights_table>,
         .set = set_choice<&S::weights, weights_table>,
         .to_key = to_key<&S::weights, &K::weights>,
         .key_hash = key_hash<&K::weights>,
         .command = "set_weights",
         .argument = "weights",
         .required = true,
         .field_reads = true,  // the fields' Laplacian (field_request)
         .lap = {{"-umbrella", nullptr, "uniform", "uniform (umbrella) weights"},
                 {"-cotangent", nullptr, "cotangent", "cotangent weights (the default)"}},
         .widget = {.panel = OptionPanel::Weights,
                    .label = "Laplacian weights",
                    .tooltip = nullptr,
                    .choice_labels = {"Umbrella (uniform)", "Cotangent"}}},
        {.id = DeformOptionId::Polygons,
         .name = "polygons",
         .kind = OptionKind::Choice,
         .effect = OptionEffect::Structure,
         .choices = choice_names<polygons_table>,
         .get = get_choice<&S::polygons, polygons_table>,
         .set = set_choice<&S::polygons, polygons_table>,
         .to_key = to_key<&S::polygons, &K::polygons>,
         .key_hash = key_hash<&K::polygons>,
         .command = "set_weights",
         .argument = "polygons",
         .lap = {{"-polygons", "", nullptr,
                  "a polygon mesh's operators: polygon (the polygon Laplacian, the default) or "
                  "fan (its fan triangulation's)"}},
         .widget = {.panel = OptionPanel::Weights,
                    .label = "Polygon meshes",
                    .tooltip = "Polygon Laplacian (Bunge et al. 2020) or the fan triangulation's "
                               "triangle operators; a triangle mesh is the same either way",
                    .choice_labels = {"Polygon Laplacian", "Fan triangulation"}}},
        {.id = DeformOptionId::AnchorWeight,
         .name = "anchor_weight",
         .kind = OptionKind::Double,
         .effect = OptionEffect::Structure,
         .min = 0.0,
         .max = 1e12,
         .above_min = true,
         .get = get_plain<&S::anchor_weight>,
         .set = set_plain<&S::anchor_weight>,
         .to_key = to_key<&S::anchor_weight, &K::anchor_weight>,
         .key_hash = key_hash<&K::anchor_weight>,
         .command = "set_anchor_weight",
         .argument = "weight",
         .required = true,
         .lap = {{"-anchor_weight", "w", nullptr,
                  "weight of the soft anchor rows (default 1; ROI handles 1000)"}},
         // Useful values span orders of magnitude: a logarithmic slider.
         .widget = {.panel = OptionPanel::Weights,
                    .label = "Anchor weight",
                    .tooltip = nullptr,
                    .slider_min = 0.01,
                    .slider_max = 1000.0,
                    .logarithmic = true,
                    .format = "%.3g"}},
        {.id = DeformOptionId::Method,
         .name = "method",
         .kind = OptionKind::Choice,
         .effect = OptionEffect::Structure,  // through the method it resolves to
         .choices = choice_names<method_table>,
         .get = get_choice<&S::method, method_table>,
         .set = set_choice<&S::method, method_table>,
         .command = "set_method",
         .argument = "method",
         .required = true,
         .lap = {{"-method", "", nullptr, "deformation method (default laplacian)"}},
         .widget = {.panel = OptionPanel::Deformation,
                    .label = "Method",
                    .tooltip = nullptr,
                    .choice_labels = method_labels()}},
        {.id = DeformOptionId::Iterations,
         .name = "iterations",
         .kind = OptionKind::Int,
         .effect = OptionEffect::Value,
         .min = 1.0,
         .max = double(kArapMaxIterations),
         .get = get_plain<&S::iterations>,
         .set = set_plain<&S::iterations>,
         .command = "set_method",
         .argument = "iterations",
         .lap = {{"-iterations", "k", nullptr,
                  "ARAP: at most k iterations (default 10, at most 10000)"}},
         // The slider spans the useful range; sessions and `lap` accept up to max.
         .widget = {.panel = OptionPanel::Deformation,
                    .label = "Iterations",
                    .tooltip = nullptr,
                    .slider_min = 1,
                    .slider_max = 100,
                    .grey_unless_read = true}},
        {.id = DeformOptionId::Tolerance,
         .name = "tolerance",
         .kind = OptionKind::Double,
         .effect = OptionEffect::Value,
         .min = 0.0,
         .max = 1.0,
         .get = get_plain<&S::tolerance>,
         .set = set_plain<&S::tolerance>,
         .command = "set_method",
         .argument = "tolerance",
         .lap = {{"-tolerance", "t", nullptr,
                  "ARAP: stop once an iteration lowers the energy by less than t (relative; "
                  "default 1e-6, 0 = never)"}},
         .widget = {.panel = OptionPanel::Deformation,
                    .label = "Tolerance",
                    .tooltip = "ARAP: stop once an iteration lowers the energy by less than this "
                               "(relative; 0 runs every iteration)",
                    .slider_min = 1e-9,
                    .slider_max = 1e-1,
                    .logarithmic = true,
                    // A precision ImGui reads (its logarithmic slider snaps to 0 below
                    // 10^-precision), in significant digits: 1e-06, not 0.000001.
                    .format = "%.9g",
                    .grey_unless_read = true}},
        {.id = DeformOptionId::Hard,
         .name = "hard",
         .kind = OptionKind::Bool,
         .effect = OptionEffect::Structure,  // through the method it resolves to
         .get = get_plain<&S::hard>,
         .set = set_plain<&S::hard>,
         .command = "set_constraints",
         .argument = "hard",
         .lap = {{"-hard", nullptr, "true",
                  "anchors as hard constraints instead of weighted rows"}},
         .widget = {.panel = OptionPanel::Deformation,
                    .label = "Hard constraints",
                    .tooltip = "Anchors exactly where they are put (no anchor weight)"}},
        {.id = DeformOptionId::HandleAsBoundary,
         .name = "handle_as_boundary",
         .kind = OptionKind::Bool,
         .effect = OptionEffect::Structure,
         .get = get_plain<&S::handle_as_boundary>,
         .set = set_plain<&S::handle_as_boundary>,
         .to_key = to_key<&S::handle_as_boundary, &K::handle_as_boundary>,
         .key_hash = key_hash<&K::handle_as_boundary>,
         .command = "set_constraints",
         .argument = "handle_as_boundary",
         .lap = {{"-roi_handle_boundary", nullptr, "true",
                  "ROI: handles as pure boundary conditions (no L row)"}},
         .widget = {.panel = OptionPanel::Deformation,
                    .label = "Handle as boundary",
                    .tooltip = "ROI editing: the handle without its Laplacian row"}},
        {.id = DeformOptionId::Live,
         .name = "live",
         .kind = OptionKind::Bool,
         .effect = OptionEffect::Front,
         .get = get_plain<&S::live>,
         .set = set_plain<&S::live>,
         .command = "set_constraints",
         .argument = "live",
         .widget = {.panel = OptionPanel::Deformation,
                    .label = "Live (solve on every move)",
                    .tooltip = nullptr}},
    };
    return table;
}

const DeformOption& deform_option(DeformOptionId id) {
    for (const DeformOption& o : deform_options()) {
        if (o.id == id)
            return o;
    }
    throw InvalidInputException("deform_option: no row for option " +
                                std::to_string(static_cast<int>(id)));
}

const DeformOption* find_deform_option(const std::string& name) {
    for (const DeformOption& o : deform_options()) {
        if (name == o.name)
            return &o;
    }
    return nullptr;
}

void check_option_range(const char* name, double value, const std::string& who) {
    const DeformOption* o = find_deform_option(name);
    if (!o || std::isnan(o->min))
        throw InvalidInputException(who + ": no method has a numeric option \"" + name + "\"");
    const bool low = o->above_min ? !(value > o->min) : !(value >= o->min);
    if (low || !(value <= o->max)) {
        char range[96];
        std::snprintf(range, sizeof range, "%s%g, %g]", o->above_min ? "(" : "[", o->min, o->max);
        throw InvalidInputException(who + ": \"" + name + "\" must be in " + range + ", got " +
                                    std::to_string(value));
    }
}

std::vector<const DeformOption*> option_widgets(OptionPanel panel) {
    std::vector<const DeformOption*> out;
    for (const DeformOption& o : deform_options()) {
        if (o.widget.panel == panel)
            out.push_back(&o);
    }
    return out;
}

namespace {

// `v` into `j[key]`; an unset value writes nothing.
void put(json& j, const char* key, const OptionValue& v) {
    std::visit(
        [&](const auto& x) {
            if constexpr (!std::is_same_v<std::decay_t<decltype(x)>, std::monostate>)
                j[key] = x;
        },
        v);
}

}  // namespace

const std::vector<std::string>& settings_command_types() {
    static const std::vector<std::string> names = [] {
        std::vector<std::string> out;
        for (const DeformOption& o : deform_options()) {
            if (std::find(out.begin(), out.end(), o.command) == out.end())
                out.emplace_back(o.command);
        }
        return out;
    }();
    return names;
}

std::vector<const DeformOption*> command_options(const std::string& type) {
    std::vector<const DeformOption*> out;
    for (const DeformOption& o : deform_options()) {
        if (type == o.command)
            out.push_back(&o);
    }
    return out;
}

// ---- the session's "settings" object ------------------------------------------------------------

json settings_to_json(const DeformSettings& s) {
    json j = json::object();
    for (const DeformOption& o : deform_options())
        put(j, o.name, o.get(s));  // unset (anchor_weight): the method's default, no key
    return j;
}

namespace {

[[noreturn]] void fail(const std::string& what) {
    throw InvalidInputException("settings: " + what);
}

// The value of `o` in `v`, with the messages the session's commands give ("settings: ...").
OptionValue read_setting(const DeformOption& o, const json& v) {
    const std::string who = "settings";
    const std::string quoted = std::string("\"") + o.name + "\"";
    switch (o.kind) {
        case OptionKind::Bool:
            if (!v.is_boolean())
                fail(quoted + " must be true or false");
            return v.get<bool>();
        case OptionKind::Int: {
            int i = 0;
            try {
                i = json_int(v, o.name, INT_MIN, INT_MAX);
            } catch (const InvalidInputException& e) {
                fail(e.what());
            }
            check_option_range(o.name, i, who);
            return i;
        }
        case OptionKind::Double: {
            if (!v.is_number())
                fail(quoted + " must be a number");
            const double d = v.get<double>();
            if (!std::isfinite(d))
                fail(quoted + " must be finite");
            check_option_range(o.name, d, who);
            return d;
        }
        case OptionKind::Choice: {
            if (!v.is_string())
                fail(quoted + " must be a string");
            const std::string name = v.get<std::string>();
            DeformSettings probe;
            try {
                o.set(probe, name);
            } catch (const InvalidInputException&) {
                std::string list;
                for (const std::string& c : o.choices())
                    list += (list.empty() ? "" : ", ") + c;
                fail(quoted + " must be one of " + list + ", got \"" + name + "\"");
            }
            return name;
        }
    }
    fail(quoted + " has no kind");
}

}  // namespace

DeformSettings settings_from_json(const json& j) {
    if (!j.is_object())
        throw InvalidInputException("settings: must be an object");
    for (const auto& item : j.items()) {
        if (!find_deform_option(item.key()))
            throw InvalidInputException("settings: unknown setting \"" + item.key() + "\"");
    }
    DeformSettings s;
    for (const DeformOption& o : deform_options()) {
        if (j.contains(o.name))
            o.set(s, read_setting(o, j.at(o.name)));
    }
    return s;
}

}  // namespace lapedit
