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
    if (o.roi) {
        out.push_back({{"type", "roi_set"},
                       {"vertices", vertices_within(mesh, o.roi->first, o.roi->second)}});
    }
    for (const AnchorArg& a : o.anchors) {
        out.push_back({{"type", "add_anchor"},
                       {"vertex", a.vertex},
                       {"kind", "handle"},
                       {"position", {a.x, a.y, a.z}}});
    }
    const char* map = colormap_name(o.draw_reds ? Colormap::Reds : Colormap::ThreeChannel).data();
    if (o.membrane) {
        // The seed picks the random fixed vertices, which only a membrane without a region
        // and without anchors has.
        Command m = {{"type", "membrane"}};
        if (o.roi)
            m.update({{"center", o.roi->first}, {"radius", o.roi->second}});
        else if (o.anchors.empty())
            m["seed"] = o.random_seed;
        out.push_back(m);
    }
    if (!o.parameterize.empty()) {
        Command p = {{"type", "parameterize"}, {"method", to_string(o.param_method)}};
        const ParameterizeRequest r = parameterize_request(o);
        if (r.second)
            p["edge"] = {r.vertex, *r.second};
        else
            p["vertex"] = r.vertex;
        if (o.param_method == ParameterizationMethod::Harmonic)
            p["boundary"] = to_string(o.param_boundary);
        out.push_back(p);
        out.push_back({{"type", "set_view"}, {"checker", true}});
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
            out.push_back({{"type", "paint_function"}, {"vertices", vertices}, {"value", value}});
        out.push_back({{"type", "show_field"},
                       {"field", "function"},
                       {"colormap", map},
                       {"interpolate", !o.no_interp}});
    } else if (!o.curvature.empty() || !o.curvature_naive.empty()) {
        out.push_back({{"type", "show_field"},
                       {"field", o.curvature.empty() ? "naive_curvature" : "mean_curvature"},
                       {"colormap", map},
                       // A few spiky vertices would otherwise take the whole colour range.
                       {"range", "percentile"},
                       {"percentile", 2.0}});
    }
    return out;
}

}  // namespace lapedit::lap
