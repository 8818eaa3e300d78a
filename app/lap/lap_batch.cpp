#include "app/lap/lap_batch.h"

#include <chrono>
#include <functional>
#include <iostream>
#include <sstream>

#include "engine/geometry/exceptions.h"
#include "engine/geometry/io.h"
#include "engine/geometry/laplacian_editing.h"

namespace lapedit::lap {
namespace {

//! Prints "lap: <what> <ms> ms" under -v.
class Timer {
public:
    Timer(bool verbose, std::ostream& out) : verbose_(verbose), out_(out) {}
    template <class F>
    auto operator()(const char* what, F&& f) {
        const auto start = std::chrono::steady_clock::now();
        auto finish = [&] {
            if (!verbose_)
                return;
            const std::chrono::duration<double, std::milli> ms =
                std::chrono::steady_clock::now() - start;
            out_ << "lap: " << what << " " << ms.count() << " ms\n";
        };
        if constexpr (std::is_void_v<decltype(f())>) {
            f();
            finish();
        } else {
            auto result = f();
            finish();
            return result;
        }
    }

private:
    bool verbose_;
    std::ostream& out_;
};

//! A flag that is parsed and validated but whose feature has not landed yet.
void refuse_pending(const LapOptions& o) {
    const std::pair<bool, const char*> pending[] = {
        {!o.input_function.empty(), "-input_function"},
        {!o.output_function.empty() && !o.membrane, "-output_function"},
        {!o.output_image.empty(), "-output_image"},
        {o.empty_value.has_value(), "-empty_value"},
        {!o.curvature.empty(), "-curvature"},
        {!o.curvature_naive.empty(), "-curvature_naive"},
        {!o.parameterize.empty(), "-parameterize"},
        {!o.texture_image.empty(), "-textureMapping"},
        {o.membrane, "-membrane"},
        {o.no_interp, "-noInterp"},
        {o.draw_reds, "-drawReds"},
        {!o.spectral.empty(), "-spectral"},
        {o.roi.has_value(), "-roi"},
        {o.eigs.has_value(), "-eigs"},
        {o.mass, "-mass"},
        {o.spectral_filter_k.has_value(), "-spectral_filter"},
        {!o.dump_matrices.empty(), "-dump_matrices"},
        {o.method != "laplacian", "-method"},
        {o.param_edge.has_value(), "-param_edge"},
    };
    for (const auto& [given, flag] : pending) {
        if (given) {
            throw InvalidInputException(std::string("lap: ") + flag +
                                        " is recognised but not implemented yet");
        }
    }
}

EditingOptions editing_options(const LapOptions& o) {
    EditingOptions e;
    e.weights.weights = o.umbrella ? Weights::Uniform : Weights::Cotangent;
    e.anchor_weight = o.anchor_weight;
    return e;
}

MatrixXd deform(const Mesh& mesh, const LapOptions& o, Timer& time) {
    std::vector<int> ids;
    MatrixXd T(o.anchors.size(), 3);
    for (size_t i = 0; i < o.anchors.size(); ++i) {
        ids.push_back(o.anchors[i].vertex);
        T.row(i) << o.anchors[i].x, o.anchors[i].y, o.anchors[i].z;
    }
    const EditingOptions options = editing_options(o);
    if (o.hard) {
        HardEditingData data;
        time("build and factorization", [&] { hard_editing_precompute(mesh, ids, options, data); });
        return time("solve", [&] { return hard_editing_solve(data, T); });
    }
    LeastSquaresEditingData data;
    time("build and factorization",
         [&] { least_squares_editing_precompute(mesh, ids, options, data); });
    return time("solve", [&] { return least_squares_editing_solve(data, T); });
}

}  // namespace

int run_lap(const LapOptions& o, std::ostream& out, std::ostream& err) {
    try {
        if (o.help) {
            out << lap_usage();
            return 0;
        }
        if (o.input_mesh.empty()) {
            err << "lap: no input mesh (give it first, or with -input_mesh)\n" << lap_usage();
            return 2;
        }
        refuse_pending(o);
        if (!o.batch) {
            throw InvalidInputException(
                "lap: the interactive editor is not available in this build yet; add -batch");
        }
        Timer time(o.verbose, out);
        Mesh mesh = time("read mesh", [&] { return read_mesh(o.input_mesh); });
        if (o.verbose) {
            out << "lap: " << o.input_mesh << ": " << mesh.num_vertices() << " vertices, "
                << mesh.num_faces() << " faces, " << mesh.topology().num_components
                << " component(s)\n";
        }
        std::vector<int> ids;
        for (const auto& a : o.anchors)
            ids.push_back(a.vertex);
        check_vertex_ids(mesh, ids, "lap: -anchor");

        if (o.output_mesh.empty()) {
            throw InvalidInputException("lap: -batch has nothing to write: give -output_mesh");
        }
        if (!o.anchors.empty())
            mesh.set_positions(deform(mesh, o, time));
        time("write mesh", [&] { write_mesh(mesh, o.output_mesh); });
        if (o.verbose)
            out << "lap: wrote " << o.output_mesh << "\n";
        return 0;
    } catch (const Exception& e) {
        err << e.what() << "\n";
        return 1;
    } catch (const std::bad_alloc&) {
        err << "lap: out of memory\n";
        return 1;
    }
}

int lap_main(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
    LapOptions options;
    try {
        options = parse_lap_options(args);
    } catch (const Exception& e) {
        err << e.what() << "\n";
        return 2;
    }
    return run_lap(options, out, err);
}

}  // namespace lapedit::lap
