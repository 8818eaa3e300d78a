#pragma once

//! \file The deformation options: one row per DeformSettings member, and everything the front
//! ends do with an option comes from that row. The session's "settings" object
//! (settings_to_json, settings_from_json), the range check of the settings commands and of
//! `lap` (check_setting), `lap`'s flags (app/lap/lap_options.cpp), the panel widgets
//! (ui/panels/option_controls.h) and the StructureKey's option fields (how a setting enters
//! the key, its hash, and so same_factorization / same_system) all read deform_options().
//!
//! The settings commands (set_weights, set_method, ...) are read, written and applied through
//! the rows that name them (SettingsCommand, command_types.h): a row is an argument of its
//! command with nothing else to write.
//!
//! Adding an option: a member of DeformSettings (document.h), one row in deform_options.cpp,
//! and the algorithm that reads it: a STRUCTURE option also gets its field in
//! StructureOptions below and is listed by the methods that read it (editing_methods.cpp); a
//! VALUE option reaches the solve through SolveValues (make_solve_values). docs/architecture.md
//! walks through an example.

#include <cstddef>
#include <limits>
#include <string>
#include <variant>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "engine/edit/document.h"

namespace lapedit {

//! The options, in the order of DeformSettings (and of the rows of deform_options()).
enum class DeformOptionId {
    Weights,
    Polygons,
    AnchorWeight,
    Method,
    Iterations,
    Tolerance,
    Hard,
    HandleAsBoundary,
    Live
};

enum class OptionKind { Bool, Int, Double, Choice };

//! What a change of the option costs.
enum class OptionEffect {
    Structure,  //!< a new precompute: part of the StructureKey, or of the method it resolves to
    Value,      //!< only a value of the solve (SolveValues): the factorization is kept
    Front,      //!< neither: when the front end solves (live)
};

//! An option's value as the table moves it: unset (an optional setting left to the method's
//! default), a flag, a whole number, a real number or a choice's name.
using OptionValue = std::variant<std::monostate, bool, int, double, std::string>;

//! The options' part of the StructureKey: what the precomputes read besides the method, the
//! anchors, the region and the rest pose. Fields a method does not read keep these defaults
//! (make_structure_key). Compared whole by same_factorization and same_system.
struct StructureOptions {
    Weights weights = Weights::Cotangent;
    PolygonOperator polygons = PolygonOperator::Polygon;  //!< every method, on a polygon mesh
    double anchor_weight = 0;         //!< LeastSquares, Roi: w of the anchor (handle) rows
    bool handle_as_boundary = false;  //!< Roi

    bool operator==(const StructureOptions& other) const = default;
};

//! One `lap` flag of an option. With a value (`-anchor_weight w`) it sets the option to it;
//! without (`-hard`, `-umbrella`) it sets the option to `sets`.
struct LapFlag {
    const char* flag;        //!< "-anchor_weight"
    const char* value_name;  //!< "w"; "" for a choice's names (a|b|c); null: no value
    const char* sets;        //!< a flag without value: the value it sets ("true", "uniform")
    const char* help;        //!< the line of `lap -help`
};

//! Where an option's widget sits.
enum class OptionPanel { Weights, Deformation };

//! The panel widget of an option: a checkbox (Bool), a slider (Int, Double) or radio buttons
//! (Choice, one per label in the order of the choice's names).
struct OptionWidget {
    OptionPanel panel;
    const char* label;
    const char* tooltip;  //!< null: none (the method's radios show the method's summary)
    //! Sliders: the span the slider offers (sessions and `lap` accept the whole range).
    double slider_min = 0, slider_max = 0;
    bool logarithmic = false;
    const char* format = "%.3f";
    //! Greyed out (still drawn, so the lines below stay put) when the method does not read it.
    bool grey_unless_read = false;
    std::vector<std::string> choice_labels = {};
};

//! One deformation option.
struct DeformOption {
    DeformOptionId id;
    const char* name;  //!< the session's settings key
    OptionKind kind;
    OptionEffect effect;
    //! Numbers: the accepted range, min exclusive when `above_min`. NaN for flags and choices.
    double min = std::numeric_limits<double>::quiet_NaN();
    double max = std::numeric_limits<double>::quiet_NaN();
    bool above_min = false;
    //! Choices: the names the session and `lap` accept, in the enum's order.
    std::vector<std::string> (*choices)() = nullptr;
    //! The member of DeformSettings it is bound to.
    OptionValue (*get)(const DeformSettings&) = nullptr;
    //! \throw InvalidInputException for a value of the wrong kind or an unknown choice.
    void (*set)(DeformSettings&, const OptionValue&) = nullptr;
    //! STRUCTURE options with a field in StructureOptions: writes it (`method_default`: the
    //! default of the method that reads it, for an unset optional setting), hashes it.
    void (*to_key)(const DeformSettings&, double method_default, StructureOptions&) = nullptr;
    std::size_t (*key_hash)(const StructureOptions&) = nullptr;
    //! The settings command that sets it, and its argument there.
    const char* command;
    const char* argument;
    bool required = false;     //!< the command must carry it (else: absent leaves it unchanged)
    bool field_reads = false;  //!< the shown fields read it: a change recomputes the field
    std::vector<LapFlag> lap = {};  //!< empty: `lap` has no flag for it
    OptionWidget widget;

    //! The default: the value in DeformSettings{}.
    OptionValue default_value() const { return get(DeformSettings{}); }
};

//! Every option, in DeformOptionId order.
const std::vector<DeformOption>& deform_options();
//! The row of `id`.
const DeformOption& deform_option(DeformOptionId id);
//! The row whose session name is `name`, or null.
const DeformOption* find_deform_option(const std::string& name);

//! Checks a numeric option against its range.
//! \throw InvalidInputException "<who>: "<name>" must be in [min, max], got <value>", or
//! "<who>: no method has a numeric option "<name>"" for a name without a range.
void check_option_range(const char* name, double value, const std::string& who);

//! The options whose widgets `panel` draws (ui/panels/option_controls.h), in the table's
//! order; every row has a widget on one panel.
std::vector<const DeformOption*> option_widgets(OptionPanel panel);

//! The settings commands, each once, in the order of the rows that name them.
const std::vector<std::string>& settings_command_types();
//! The rows that are arguments of settings command `type` (the table's order); empty for a
//! name that is not a settings command.
std::vector<const DeformOption*> command_options(const std::string& type);

//! Settings as JSON (the session's "settings" object) and back; unknown keys are an error.
nlohmann::json settings_to_json(const DeformSettings& settings);
//! \throw InvalidInputException "settings: ..." naming the key and what it must be.
DeformSettings settings_from_json(const nlohmann::json& json);

}  // namespace lapedit
