#include "engine/edit/command_names.h"

#include <cstdio>

#include "engine/edit/deform_options.h"
#include "engine/geometry/core/enum_names.h"

namespace lapedit {
namespace {

std::string count(size_t n, const char* one, const char* many) {
    return std::to_string(n) + " " + (n == 1 ? one : many);
}

std::string kind_word(AnchorKind kind) {
    return kind == AnchorKind::Handle ? "handle" : "fixed";
}

std::string number(double v) {
    char text[32];
    std::snprintf(text, sizeof text, "%g", v);
    return text;
}

std::string setting_word(const SettingValue& v) {
    if (const bool* b = std::get_if<bool>(&v))
        return *b ? "on" : "off";
    if (const int* i = std::get_if<int>(&v))
        return std::to_string(*i);
    if (const Real* r = std::get_if<Real>(&v))
        return number(r->value);
    return std::get<std::string>(v);
}

struct Describe {
    std::string operator()(const AddAnchorCommand& c) const {
        return "Add " + kind_word(c.kind.value) + " anchor on vertex " + std::to_string(c.vertex);
    }
    std::string operator()(const MoveAnchorCommand& c) const {
        return "Move anchor on vertex " + std::to_string(c.vertex);
    }
    std::string operator()(const RemoveAnchorCommand& c) const {
        return "Remove anchor on vertex " + std::to_string(c.vertex);
    }
    std::string operator()(const ClearAnchorsCommand&) const { return "Clear anchors"; }
    // A settings command in the words of its option table rows: "Set method arap, iterations 20".
    std::string operator()(const SettingsCommand& c) const {
        std::string s = "Set";
        const char* sep = " ";
        for (const SettingArgument& a : c.arguments) {
            s += sep;
            s += deform_option(a.option).argument;
            s += " " + setting_word(a.value);
            sep = ", ";
        }
        return s;
    }
    std::string operator()(const UpdateCommand&) const { return "Update the solve"; }
    std::string operator()(const ResetCommand&) const { return "Reset"; }
    std::string operator()(const RoiSetCommand& c) const {
        return "Set region of interest (" + count(c.vertices.size(), "vertex", "vertices") + ")";
    }
    std::string operator()(const RoiPaintCommand& c) const {
        return std::string(c.erase.value_or(false) ? "Erase" : "Paint") + " region of interest (" +
               count(c.vertices.size(), "vertex", "vertices") + ")";
    }
    std::string operator()(const ClearRoiCommand&) const { return "Clear region of interest"; }
    std::string operator()(const PaintFunctionCommand& c) const {
        return "Paint function " + number(c.value.value) + " (" +
               count(c.vertices.size(), "vertex", "vertices") + ")";
    }
    std::string operator()(const ClearFunctionCommand&) const { return "Clear painted function"; }
    std::string operator()(const MembraneCommand&) const { return "Membrane"; }
    std::string operator()(const ParameterizeCommand& c) const {
        return std::string("Parameterize: ") +
               name_in(parameterization_method_names(), c.method.value);
    }
    std::string operator()(const ShowFieldCommand& c) const {
        return std::string("Show field: ") + to_string(c.field.value);
    }
    std::string operator()(const SetViewCommand&) const { return "View settings"; }
    std::string operator()(const CameraCommand&) const { return "Camera"; }
    std::string operator()(const ScreenshotCommand& c) const { return "Screenshot " + c.name; }
    std::string operator()(const AddGroupCommand& c) const {
        return "Add " + kind_word(c.kind.value) + " group (" +
               count(c.vertices.size(), "vertex", "vertices") + ")";
    }
    std::string operator()(const TransformGroupCommand& c) const {
        return "Transform group " + std::to_string(c.group);
    }
    std::string operator()(const RemoveGroupCommand& c) const {
        return "Remove group " + std::to_string(c.group);
    }
    std::string operator()(const SetGroupCommand& c) const {
        return "Change group " + std::to_string(c.group);
    }
    std::string operator()(const SetAnchorCommand& c) const {
        return "Make anchor on vertex " + std::to_string(c.vertex) + " " + kind_word(c.kind.value);
    }
    std::string operator()(const MoveAnchorsCommand& c) const {
        return "Move " + count(c.vertices.size(), "anchor", "anchors");
    }
    std::string operator()(const SelectCommand& c) const {
        return c.vertices.empty() ? std::string("Select nothing")
                                  : "Select " + count(c.vertices.size(), "vertex", "vertices");
    }
    std::string operator()(const ApplyShapeAsRestCommand&) const { return "Apply shape as rest"; }
};

}  // namespace

std::string describe_command(const Command& command) {
    std::string s = std::visit(Describe{}, command);
    if (failed_reason(command))
        s += " (failed)";
    return s;
}

}  // namespace lapedit
