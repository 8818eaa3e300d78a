#include "ui/panels/panel_commands.h"

#include <cmath>

namespace lapedit::ui {

Command set_weights_command(Weights weights) {
    return {{"type", "set_weights"}, {"weights", to_string(weights)}};
}

Command set_anchor_weight_command(double weight) {
    return {{"type", "set_anchor_weight"}, {"weight", weight}};
}

Command set_method_command(DeformationMethod method, int iterations) {
    return {{"type", "set_method"}, {"method", to_string(method)}, {"iterations", iterations}};
}

Command set_constraints_command(const DeformSettings& settings) {
    return {{"type", "set_constraints"},
            {"hard", settings.hard},
            {"handle_as_boundary", settings.handle_as_boundary},
            {"live", settings.live}};
}

Command update_command() {
    return {{"type", "update"}};
}

Command reset_command() {
    return {{"type", "reset"}};
}

Command clear_anchors_command() {
    return {{"type", "clear_anchors"}};
}

Command apply_shape_as_rest_command() {
    return {{"type", "apply_shape_as_rest"}};
}

Command roi_set_command(const std::vector<int>& vertices) {
    return {{"type", "roi_set"}, {"vertices", vertices}};
}

Command clear_roi_command() {
    return {{"type", "clear_roi"}};
}

Command clear_function_command() {
    return {{"type", "clear_function"}};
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
    return {{"type", "set_anchor"},
            {"vertex", vertex},
            {"kind", kind == AnchorKind::Fixed ? "fixed" : "handle"}};
}

Command membrane_command(const PanelState& panels, bool has_anchors) {
    // With anchors the Editor fixes them and ignores count and seed: leave those out so the
    // session does not claim a sampling that did not happen.
    if (has_anchors)
        return {{"type", "membrane"}};
    return {{"type", "membrane"}, {"count", panels.membrane_count}, {"seed", panels.membrane_seed}};
}

Command membrane_region_command(int center, double radius) {
    return {{"type", "membrane"}, {"center", center}, {"radius", radius}};
}

Command parameterize_command(const PanelState& panels, int vertex) {
    const ParameterizationMethod m = panels.parameterize_method;
    Command c = {{"type", "parameterize"}, {"method", to_string(m)}, {"vertex", vertex}};
    if (m == ParameterizationMethod::Harmonic)
        c["boundary"] = to_string(panels.parameterize_boundary);
    return c;
}

Command set_view_command(bool uv_view, bool checker) {
    return {{"type", "set_view"}, {"mode", uv_view ? "uv" : "3d"}, {"checker", checker}};
}

Command show_field_command(const FieldSettings& field) {
    Command c = {{"type", "show_field"},
                 {"field", to_string(field.kind)},
                 {"colormap", std::string(colormap_name(field.colormap))},
                 {"range", name_in(range_mode_names(), field.range)}};
    if (field.kind == FieldKind::Eigenvector)
        c["index"] = field.eigen_index;
    if (field.kind == FieldKind::Function)
        c["interpolate"] = field.interpolate;
    if (field.range == RangeMode::Percentile)
        c["percentile"] = field.percentile;
    if (field.range == RangeMode::Manual) {
        c["min"] = field.min;
        c["max"] = field.max;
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
