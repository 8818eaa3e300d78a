#include "ui/panels/panel_commands.h"

#include <cmath>

namespace lapedit::ui {

Command update_command() {
    return UpdateCommand{};
}

Command reset_command() {
    return ResetCommand{};
}

Command clear_anchors_command() {
    return ClearAnchorsCommand{};
}

Command apply_shape_as_rest_command() {
    return ApplyShapeAsRestCommand{};
}

Command roi_set_command(const std::vector<int>& vertices) {
    return RoiSetCommand{.vertices = vertices};
}

Command clear_roi_command() {
    return ClearRoiCommand{};
}

Command clear_function_command() {
    return ClearFunctionCommand{};
}

double world_radius(double relative, double bbox_diagonal) {
    return relative * bbox_diagonal;
}

int pick_vertex(int preferred, int selected, int num_vertices, int fallback) {
    if (preferred >= 0 && preferred < num_vertices)
        return preferred;
    if (selected >= 0 && selected < num_vertices)
        return selected;
    return fallback;
}

Command set_anchor_kind_command(int vertex, AnchorKind kind) {
    return SetAnchorCommand{.vertex = vertex, .kind = kind};
}

MembraneCommand membrane_command(const PanelState& panels, bool has_anchors) {
    // With anchors the Editor fixes them and ignores count and seed: leave those out so the
    // session does not claim a sampling that did not happen.
    if (has_anchors)
        return MembraneCommand{};
    return MembraneCommand{.count = panels.membrane_count, .seed = panels.membrane_seed};
}

MembraneCommand membrane_region_command(int center, double radius) {
    return MembraneCommand{.center = center, .radius = Real(radius)};
}

Command parameterize_command(const PanelState& panels, int vertex) {
    const ParameterizationMethod m = panels.parameterize_method;
    ParameterizeCommand c{.method = m, .vertex = vertex};
    if (m == ParameterizationMethod::Harmonic)
        c.boundary = panels.parameterize_boundary;
    return c;
}

Command set_view_command(bool uv_view, bool checker) {
    return SetViewCommand{.mode = Named<bool>(uv_view), .checker = checker};
}

Command show_field_command(const FieldSettings& field) {
    ShowFieldCommand c{
        .field = field.kind, .colormap = field.colormap, .range = Named<RangeMode>(field.range)};
    if (field.kind == FieldKind::Eigenvector)
        c.index = field.eigen_index;
    if (field.kind == FieldKind::Function)
        c.interpolate = field.interpolate;
    if (field.range == RangeMode::Percentile)
        c.percentile = Real(field.percentile);
    if (field.range == RangeMode::Manual) {
        c.min = Real(field.min);
        c.max = Real(field.max);
    }
    return c;
}

bool valid_field_settings(const FieldSettings& field) {
    const bool known_colormap =
        find_name(colormap_names(), colormap_name(field.colormap)).has_value();
    const bool percentile_ok =
        field.range != RangeMode::Percentile ||
        (std::isfinite(field.percentile) && field.percentile >= 0 && field.percentile < 50);
    const bool manual_ok =
        field.range != RangeMode::Manual ||
        (std::isfinite(field.min) && std::isfinite(field.max) && field.min < field.max);
    return known_colormap && percentile_ok && manual_ok && field.eigen_index >= 0;
}

}  // namespace lapedit::ui
