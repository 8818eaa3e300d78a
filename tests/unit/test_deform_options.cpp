// The deformation option table (engine/edit/deform_options.h), enumerated: every row
// round-trips through the session's settings object, `lap` accepts its flags and their values
// reach DeformSettings, the panels list a widget for it whose command the session accepts, and
// its STRUCTURE / VALUE / FRONT effect is what the structure key says.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <string>
#include <variant>

#include <gtest/gtest.h>

#include "app/lap/lap_editor.h"
#include "app/lap/lap_options.h"
#include "engine/edit/commands.h"
#include "engine/edit/deform_options.h"
#include "engine/edit/editing_methods.h"
#include "engine/geometry/core/exceptions.h"

namespace lapedit {
namespace {

using nlohmann::json;

// A valid value of `o` other than its default.
OptionValue other_value(const DeformOption& o) {
    const OptionValue d = o.default_value();
    switch (o.kind) {
        case OptionKind::Bool:
            return !std::get<bool>(d);
        case OptionKind::Int: {
            const int v = std::get<int>(d);
            return v + 1 <= o.max ? v + 1 : v - 1;
        }
        case OptionKind::Double: {
            const double top = std::min(o.max, o.min + 10.0);
            double v = o.min + 0.75 * (top - o.min);
            if (const double* x = std::get_if<double>(&d); x && *x == v)
                v = o.min + 0.5 * (top - o.min);
            return v;
        }
        case OptionKind::Choice:
            for (const std::string& name : o.choices()) {
                if (OptionValue(name) != d)
                    return name;
            }
            break;
    }
    ADD_FAILURE() << o.name << ": no other value";
    return d;
}

std::string deform_options_text_of(const OptionValue& v) {
    if (const bool* b = std::get_if<bool>(&v))
        return *b ? "true" : "false";
    if (const int* i = std::get_if<int>(&v))
        return std::to_string(*i);
    if (const double* d = std::get_if<double>(&v)) {
        char buf[64];
        std::snprintf(buf, sizeof buf, "%.17g", *d);
        return buf;
    }
    if (const std::string* s = std::get_if<std::string>(&v))
        return *s;
    return "";
}

DeformSettings with(const DeformOption& o, const OptionValue& v, DeformSettings s = {}) {
    o.set(s, v);
    return s;
}

TEST(DeformOptions, the_table_has_one_row_per_option_in_id_order) {
    const std::vector<DeformOption>& rows = deform_options();
    ASSERT_FALSE(rows.empty());
    std::set<std::string> names;
    for (size_t i = 0; i < rows.size(); ++i) {
        EXPECT_EQ(static_cast<size_t>(rows[i].id), i) << rows[i].name;
        EXPECT_TRUE(names.insert(rows[i].name).second) << rows[i].name;
        EXPECT_EQ(&deform_option(rows[i].id), &rows[i]);
        EXPECT_EQ(find_deform_option(rows[i].name), &rows[i]);
        EXPECT_NE(other_value(rows[i]), rows[i].default_value()) << rows[i].name;
    }
}

TEST(DeformOptions, every_option_round_trips_through_the_session_settings) {
    for (const DeformOption& o : deform_options()) {
        SCOPED_TRACE(o.name);
        const OptionValue v = other_value(o);
        const DeformSettings s = with(o, v);
        const json j = settings_to_json(s);
        ASSERT_TRUE(j.contains(o.name));
        const DeformSettings back = settings_from_json(j);
        EXPECT_EQ(o.get(back), v);
        EXPECT_EQ(settings_to_json(back).dump(), j.dump());
        // Every other option keeps its default.
        for (const DeformOption& other : deform_options()) {
            if (&other != &o) {
                EXPECT_EQ(other.get(back), other.default_value()) << other.name;
            }
        }
    }
}

TEST(DeformOptions, the_settings_object_keeps_its_bytes_and_messages) {
    EXPECT_EQ(
        settings_to_json(DeformSettings{}).dump(),
        R"({"handle_as_boundary":false,"hard":false,"iterations":10,"live":true,)"
        R"("method":"laplacian","polygons":"polygon","tolerance":1e-06,"weights":"cotangent"})");
    DeformSettings s;
    s.anchor_weight = 5;
    s.method = DeformationMethod::Arap;
    EXPECT_EQ(settings_to_json(s)["anchor_weight"], 5.0);
    const auto message = [](const json& j) {
        try {
            settings_from_json(j);
        } catch (const InvalidInputException& e) {
            return std::string(e.what());
        }
        return std::string("accepted");
    };
    EXPECT_EQ(message({{"bogus", 1}}), "settings: unknown setting \"bogus\"");
    EXPECT_EQ(message(json::array()), "settings: must be an object");
    EXPECT_EQ(message({{"weights", "x"}}),
              "settings: \"weights\" must be one of uniform, cotangent, got \"x\"");
    EXPECT_EQ(message({{"weights", 1}}), "settings: \"weights\" must be a string");
    EXPECT_EQ(message({{"hard", 1}}), "settings: \"hard\" must be true or false");
    EXPECT_EQ(message({{"anchor_weight", "a"}}), "settings: \"anchor_weight\" must be a number");
    EXPECT_EQ(message({{"anchor_weight", 0}}),
              "settings: \"anchor_weight\" must be in (0, 1e+12], got 0.000000");
    EXPECT_EQ(message({{"iterations", 0}}),
              "settings: \"iterations\" must be in [1, 10000], got 0.000000");
    EXPECT_EQ(message({{"tolerance", 2}}),
              "settings: \"tolerance\" must be in [0, 1], got 2.000000");
}

// `v` as a settings command's JSON writes it.
json json_of(const OptionValue& v) {
    return std::visit(
        [](const auto& x) -> json {
            if constexpr (std::is_same_v<std::decay_t<decltype(x)>, std::monostate>)
                return nullptr;
            else
                return x;
        },
        v);
}

std::string deform_options_refusal(const json& j) {
    try {
        command_from_json(j);
    } catch (const InvalidInputException& e) {
        return e.what();
    }
    return "accepted";
}

// A row alone makes its option an argument of its settings command: read, checked, written to
// the same bytes and applied, with no line of the command's own.
TEST(DeformOptions, every_row_is_an_argument_of_its_settings_command) {
    const Mesh none;
    for (const DeformOption& o : deform_options()) {
        SCOPED_TRACE(o.name);
        const auto& settings = settings_command_types();
        EXPECT_NE(std::find(settings.begin(), settings.end(), o.command), settings.end());
        const auto& types = command_types();
        EXPECT_NE(std::find(types.begin(), types.end(), o.command), types.end());

        // The command with this argument set to another value, and the command's other
        // required arguments at their defaults.
        const OptionValue value = other_value(o);
        json j = {{"type", o.command}, {o.argument, json_of(value)}};
        for (const DeformOption* other : command_options(o.command)) {
            if (other != &o && other->required)
                j[other->argument] = json_of(other->default_value());
        }
        const Command c = command_from_json(j);
        ASSERT_TRUE(std::holds_alternative<SettingsCommand>(c));
        EXPECT_EQ(command_type(c), o.command);
        const auto& arguments = std::get<SettingsCommand>(c).arguments;
        const auto it = std::find_if(arguments.begin(), arguments.end(),
                                     [&](const SettingArgument& a) { return a.option == o.id; });
        ASSERT_NE(it, arguments.end());
        EXPECT_EQ(option_value(it->value), value);
        EXPECT_EQ(command_to_json(c).dump(), j.dump());
        EXPECT_GT(command_bytes(c), sizeof(Command));

        // Applied, it sets this option and no other (the required ones were defaults).
        Document doc;
        ASSERT_NO_THROW(apply_command(none, c, doc)) << j.dump();
        EXPECT_EQ(o.get(doc.deform), value);
        EXPECT_EQ(settings_to_json(doc.deform), settings_to_json(with(o, value)));

        // The checks come from the row: a required argument is missing, a value of the wrong
        // kind and a number out of range are refused, naming the command and the argument.
        const std::string who = std::string(o.command) + ": ";
        json missing = j;
        missing.erase(o.argument);
        if (o.required) {
            EXPECT_EQ(deform_options_refusal(missing),
                      who + "missing argument \"" + o.argument + "\"");
        } else {
            EXPECT_EQ(deform_options_refusal(missing), "accepted");
        }
        json wrong = j;
        wrong[o.argument] = o.kind == OptionKind::Choice ? json(1) : json("x");
        EXPECT_EQ(deform_options_refusal(wrong).rfind(who + "\"" + o.argument + "\" must be", 0),
                  0u)
            << deform_options_refusal(wrong);
        if (o.kind == OptionKind::Choice) {
            wrong[o.argument] = "no such name";
            EXPECT_NE(deform_options_refusal(wrong).find("must be one of"), std::string::npos);
        }
        if (o.kind == OptionKind::Int || o.kind == OptionKind::Double) {
            wrong[o.argument] =
                o.kind == OptionKind::Int ? json(static_cast<int>(o.max) + 1) : json(o.max + 1);
            EXPECT_EQ(deform_options_refusal(wrong).rfind(who + "\"" + o.name + "\" must be in", 0),
                      0u)
                << deform_options_refusal(wrong);
        }
        json unknown = j;
        unknown["bogus"] = 1;
        EXPECT_EQ(deform_options_refusal(unknown), who + "unknown argument \"bogus\"");

        // What the panel emits for it re-reads to the same bytes.
        const json emitted = command_to_json(option_command(with(o, value), o.id));
        EXPECT_EQ(command_to_json(command_from_json(emitted)).dump(), emitted.dump());
    }
}

TEST(DeformOptions, every_lap_flag_reaches_the_deform_settings) {
    int flags = 0;
    for (const DeformOption& o : deform_options()) {
        for (const LapFlag& lap : o.lap) {
            SCOPED_TRACE(lap.flag);
            ++flags;
            std::vector<std::string> args = {"m.off", lap.flag};
            OptionValue expected;
            if (lap.value_name) {
                expected = other_value(o);
                args.push_back(deform_options_text_of(expected));
            } else {
                const DeformSettings set = with(
                    o, o.kind == OptionKind::Bool ? OptionValue(std::string(lap.sets) == "true")
                                                  : OptionValue(std::string(lap.sets)));
                expected = o.get(set);
            }
            const lap::LapOptions parsed = lap::parse_lap_options(args);
            EXPECT_EQ(o.get(lap::editor_settings(parsed)), expected);
            EXPECT_TRUE(parsed.given.count(lap.flag));
            // The usage text lists it.
            EXPECT_NE(lap::lap_usage().find(std::string("  ") + lap.flag), std::string::npos);
            if (lap.value_name && o.kind != OptionKind::Choice && o.kind != OptionKind::Bool) {
                // Out of its range: refused, naming the flag and the option.
                const std::string bad = deform_options_text_of(o.max + 1);
                try {
                    lap::parse_lap_options({"m.off", lap.flag, bad});
                    ADD_FAILURE() << "accepted " << bad;
                } catch (const InvalidInputException& e) {
                    EXPECT_NE(std::string(e.what()).find(std::string("lap: ") + lap.flag + ": \"" +
                                                         o.name + "\" must be in"),
                              std::string::npos)
                        << e.what();
                }
            }
        }
    }
    EXPECT_GE(flags, 8);
    EXPECT_TRUE(lap::parse_lap_options({"m.off", "-umbrella"}).umbrella);
}

TEST(DeformOptions, every_option_has_a_panel_widget_whose_command_the_session_accepts) {
    std::set<DeformOptionId> listed;
    for (const OptionPanel panel : {OptionPanel::Weights, OptionPanel::Deformation}) {
        for (const DeformOption* o : option_widgets(panel)) {
            EXPECT_TRUE(listed.insert(o->id).second) << o->name;
            EXPECT_NE(o->widget.label, nullptr);
            if (o->kind == OptionKind::Choice) {
                EXPECT_EQ(o->widget.choice_labels.size(), o->choices().size()) << o->name;
            }
            if (o->kind == OptionKind::Int || o->kind == OptionKind::Double) {
                EXPECT_LT(o->widget.slider_min, o->widget.slider_max) << o->name;
                EXPECT_GE(o->widget.slider_min, o->min) << o->name;
            }
        }
    }
    EXPECT_EQ(listed.size(), deform_options().size());

    const Mesh none;
    for (const DeformOption& o : deform_options()) {
        SCOPED_TRACE(o.name);
        const DeformSettings next = with(o, other_value(o));
        const SettingsCommand c = option_command(next, o.id);
        EXPECT_EQ(command_type(c), o.command);
        Document doc;
        ASSERT_NO_THROW(apply_command(none, c, doc)) << command_to_json(c).dump();
        EXPECT_EQ(o.get(doc.deform), o.get(next));
        EXPECT_EQ(settings_to_json(doc.deform), settings_to_json(next));
    }
}

// Settings that resolve to `m`, and the ROI that goes with it.
std::pair<DeformSettings, std::vector<int>> resolving_to(EditingMethod m) {
    DeformSettings s;
    std::vector<int> roi;
    switch (m) {
        case EditingMethod::LeastSquares:
            break;
        case EditingMethod::Hard:
            s.hard = true;
            break;
        case EditingMethod::Roi:
            roi = {0, 1, 2, 3};
            break;
        case EditingMethod::Bilaplacian:
            s.method = DeformationMethod::Bilaplacian;
            break;
        case EditingMethod::Arap:
            s.method = DeformationMethod::Arap;
            break;
    }
    return {s, roi};
}

TEST(DeformOptions, structure_options_change_the_factorization_value_options_do_not) {
    for (const DeformOption& o : deform_options()) {
        SCOPED_TRACE(o.name);
        bool changed_somewhere = false;
        for (const EditingMethodDef& def : editing_methods()) {
            SCOPED_TRACE(to_string(def.method));
            const auto [base, roi] = resolving_to(def.method);
            ASSERT_EQ(resolve_editing_method(base, !roi.empty()), def.method);
            const DeformSettings changed = with(o, other_value(o), base);
            const StructureKey a = make_structure_key(base, {1}, roi);
            const StructureKey b = make_structure_key(changed, {1}, roi);
            const bool same = same_factorization(a, b);
            EXPECT_EQ(same, same_system(a, b));
            if (o.effect != OptionEffect::Structure) {
                EXPECT_TRUE(same);
                EXPECT_TRUE(a == b);
            } else if (def.option(o.id)) {
                // A method that reads a structure option prepares again when it changes.
                EXPECT_FALSE(same);
                EXPECT_NE(StructureKeyHash()(a), StructureKeyHash()(b));
            }
            changed_somewhere = changed_somewhere || !same;
            // A method reads a STRUCTURE option through its key, a VALUE option through the
            // solve's values: the table and the methods agree on which is which.
            if (const MethodOption* m = def.option(o.id)) {
                EXPECT_EQ(m->structural, o.effect == OptionEffect::Structure);
            }
        }
        EXPECT_EQ(changed_somewhere, o.effect == OptionEffect::Structure);
    }
}

TEST(DeformOptions, the_methods_ranges_are_the_rows_ranges) {
    for (const EditingMethodDef& def : editing_methods()) {
        for (const MethodOption& m : def.options) {
            const DeformOption& row = deform_option(m.id);
            EXPECT_STREQ(m.name, row.name);
            EXPECT_EQ(std::isnan(m.min), std::isnan(row.min));
            if (!std::isnan(row.min)) {
                EXPECT_EQ(m.min, row.min);
                EXPECT_EQ(m.max, row.max);
                EXPECT_EQ(m.above_min, row.above_min);
            }
        }
    }
    EXPECT_THROW(check_setting("iterations", 0, "t"), InvalidInputException);
    EXPECT_NO_THROW(check_setting("iterations", 1, "t"));
    EXPECT_THROW(check_setting("hard", 1, "t"), InvalidInputException);  // not a number
}

}  // namespace
}  // namespace lapedit
