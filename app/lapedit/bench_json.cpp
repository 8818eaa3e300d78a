#include <cmath>
#include <thread>

#include "app/lapedit/bench_report.h"

namespace lapedit {

namespace {

using nlohmann::json;

json number(double v) {
    return std::isfinite(v) ? json(v) : json(nullptr);
}

// What every method's object has (nlohmann::json sorts an object's keys: the order here does
// not reach the output).
json method_json(const MethodFigures& f) {
    return {{"assemble_s", number(f.assemble)},    {"analyze_s", number(f.analyze)},
            {"factor_s", number(f.factor)},        {"add_anchor_s", number(f.add)},
            {"remove_anchor_s", number(f.remove)}, {"frame_normals_s", number(f.normals)},
            {"factor_nonzeros", number(f.nnz)},    {"limit_12_byte_s", number(f.limit)}};
}

json with(json base, const json& more) {
    base.update(more);
    return base;
}

json linear_json(const LinearFigures& f) {
    return with(method_json(f),
                {{"basis_s", number(f.basis)},
                 {"add_anchor_full_prepare_s", number(f.add_full)},
                 {"remove_anchor_full_prepare_s", number(f.remove_full)},
                 {"frame_basis_product_s", number(f.product)},
                 {"frame_buffer_s", number(f.buffer)},
                 {"frame_sweep_solve_s", number(f.sweep_frame)},
                 {"eigen_simplicial_llt_factor_s", number(f.eigen_factor)},
                 {"eigen_simplicial_llt_solve_s", number(f.eigen_solve)},
                 {"basis_vs_solve_relative_difference", number(f.basis_difference)}});
}

json iterative_json(const IterativeFigures& f) {
    json j = with(method_json(f), {{"local_step_s", number(f.local)},
                                   {"global_step_s", number(f.global)},
                                   {"global_sweep_s", number(f.sweep)},
                                   {"frame_solve_s", number(f.frame)}});
    // The reference, CGAL on the same controls.
    j["cgal_preprocess_s"] = number(f.cgal_preprocess);
    j["cgal_deform1_s"] = number(f.cgal_deform);
    j["cgal_assembly_s"] = number(f.cgal_assembly);
    return j;
}

json layout_json(const LayoutFigures& f) {
    return {{"analyze_s", number(f.analyze)},
            {"factor_s", number(f.factor)},
            {"sweep_solve_3_columns_s", number(f.sweep)},
            {"cholmod_solve2_3_columns_s", number(f.backend_solve)}};
}

// The figures of one size that are not a method's.
json parts_json(const SizeFigures& s) {
    return {{"cholmod_layouts",
             {{"auto_picks_supernodal", s.cholmod.auto_supernodal},
              {"supernodal", layout_json(s.cholmod.supernodal)},
              {"simplicial", layout_json(s.cholmod.simplicial)}}},
            {"region_drag",
             {{"region_vertices", s.region.vertices},
              {"basis_4_columns_s", number(s.region.basis)},
              {"frame_s", number(s.region.frame)},
              {"one_column_per_vertex_bytes", number(s.region.per_vertex_bytes)},
              {"vs_solve_relative_difference", number(s.region.difference)}}},
            {"vertex_normals",
             {{"precompute_s", number(s.normals.precompute)},
              {"serial_pass_s", number(s.normals.serial)},
              {"gather_1_thread_s", number(s.normals.gather1)},
              {"gather_2_threads_s", number(s.normals.gather2)}}},
            {"ui_frame", s.ui_measured ? json{{"idle_ms", s.ui.idle_ms},
                                              {"preparing_ms", s.ui.preparing_ms},
                                              {"idle_frames", s.ui.idle_frames},
                                              {"preparing_frames", s.ui.preparing_frames},
                                              {"prepare_s", s.ui.prepare_s}}
                                       : json(nullptr)},
            {"skipped", s.skipped},
            {"session_peak_memory_GB", number(s.session_peak_gb)}};
}

// One size: its label and vertex count, one object per method under the method table's name,
// and the other parts.
json size_json(const SizeFigures& s, const BenchContext& ctx) {
    json j = parts_json(s);
    j["label"] = s.label;
    j["vertices"] = s.vertices;
    for (const auto& [method, f] : s.linear)
        j[to_string(method)] = linear_json(f);
    for (const auto& [method, f] : s.iterative)
        j[to_string(method)] = iterative_json(f);
    j["editor_path"] = editor_path_json(s, ctx);
    return j;
}

json target_json(const Target& t) {
    return {{"name", t.name},           {"size", t.size},
            {"value", number(t.value)}, {"target", t.target},
            {"unit", t.unit},           {"met", std::isfinite(t.value) && t.value <= t.target}};
}

}  // namespace

json to_json(const std::vector<SizeFigures>& sizes, const BenchContext& ctx,
             const std::string& mesh_path) {
    json j;
    j["mesh"] = mesh_path;
    j["machine"] = {{"read_bandwidth_GBps", ctx.bandwidth_gbs},
                    {"bandwidth_threads", 2},
                    {"hardware_threads", std::thread::hardware_concurrency()}};
    j["frames"] = ctx.frames;
    j["cgal_available"] = ctx.cgal;
    j["sizes"] = json::array();
    j["targets"] = json::array();
    for (const SizeFigures& s : sizes) {
        j["sizes"].push_back(size_json(s, ctx));
        for (const Target& t : targets_of(s, ctx))
            j["targets"].push_back(target_json(t));
    }
    return j;
}

}  // namespace lapedit
