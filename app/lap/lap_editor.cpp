#include "app/lap/lap_editor.h"

#include <cmath>
#include <map>

#include "app/lap/lap_steps.h"
#include "engine/geometry/io/field_io.h"
#include "engine/geometry/operators/geodesic.h"

namespace lapedit::lap {

DeformSettings editor_settings(const LapOptions& o) {
    return o.deform;  // the option table's flags set it (lap_options.cpp)
}

std::vector<Command> editor_commands(const LapOptions& o, const Mesh& mesh) {
    std::vector<Command> out;
    if (o.roi)
        out.push_back(
            RoiSetCommand{.vertices = vertices_within(mesh, o.roi->first, o.roi->second)});
    for (const AnchorArg& a : o.anchors) {
        out.push_back(AddAnchorCommand{.vertex = a.vertex,
                                       .kind = AnchorKind::Handle,
                                       .position = Point{Real(a.x), Real(a.y), Real(a.z)}});
    }
    const Colormap map = o.draw_reds ? Colormap::Reds : Colormap::ThreeChannel;
    if (o.membrane) {
        // The seed picks the random fixed vertices, which only a membrane without a region
        // and without anchors has.
        MembraneCommand m;
        if (o.roi) {
            m.center = o.roi->first;
            m.radius = Real(o.roi->second);
        } else if (o.anchors.empty()) {
            m.seed = static_cast<int>(o.random_seed);  // `-seed` is at most INT_MAX
        }
        out.push_back(m);
    }
    if (!o.parameterize.empty()) {
        ParameterizeCommand p{.method = o.param_method};
        const ParameterizeRequest r = parameterize_request(o);
        if (r.second)
            p.edge = std::vector<int>{r.vertex, *r.second};
        else
            p.vertex = r.vertex;
        if (o.param_method == ParameterizationMethod::Harmonic)
            p.boundary = o.param_boundary;
        out.push_back(p);
        out.push_back(SetViewCommand{.checker = true});
    }
    if (!o.input_function.empty()) {
        // One paint command per distinct value keeps the session readable.
        const VectorXd f =
            read_vertex_function(o.input_function, mesh.num_vertices(), o.empty_value);
        std::map<double, std::vector<int>> by_value;
        for (int v = 0; v < f.size(); ++v) {
            if (std::isfinite(f[v]))
                by_value[f[v]].push_back(v);
        }
        for (const auto& [value, vertices] : by_value)
            out.push_back(PaintFunctionCommand{.vertices = vertices, .value = Real(value)});
        out.push_back(ShowFieldCommand{
            .field = FieldKind::Function, .colormap = map, .interpolate = !o.no_interp});
    } else if (!o.curvature.empty() || !o.curvature_naive.empty()) {
        out.push_back(ShowFieldCommand{
            .field = o.curvature.empty() ? FieldKind::NaiveCurvature : FieldKind::MeanCurvature,
            .colormap = map,
            // A few spiky vertices would otherwise take the whole colour range.
            .range = RangeMode::Percentile,
            .percentile = Real(2.0)});
    }
    return out;
}

}  // namespace lapedit::lap
