#include "engine/edit/operations.h"

#include <algorithm>
#include <string>

#include "engine/geometry/core/exceptions.h"
#include "engine/geometry/mesh/frame.h"
#include "engine/geometry/operators/curvature.h"
#include "engine/geometry/operators/interpolation.h"
#include "engine/geometry/operators/spectral.h"

namespace lapedit {

std::string membrane_refusal(const Mesh& mesh, const MembraneRequest& r) {
    if (r.region)
        return "";
    if (!r.anchors.empty())
        return membrane_fixed_refusal(mesh, r.anchors);
    if (r.count < 1)
        return "no fixed vertex given";
    return membrane_fixed_refusal(mesh, sample_vertices(mesh, r.count, r.random_seed));
}

MembraneResult run_membrane(const Mesh& mesh, const MembraneRequest& r) {
    if (const std::string refusal = membrane_refusal(mesh, r); !refusal.empty())
        throw InvalidInputException("run_membrane: " + refusal);
    // In the mesh's frame (frame.h): the radius and the targets in, the positions out (the
    // fixed vertices exactly where they were or were put).
    if (const GeometryFrame frame = frame_of(mesh); !frame.identity()) {
        MembraneRequest local = r;
        if (local.region)
            local.region->second = frame.to_world_units(r.region->second, -1);
        if (local.targets.size() > 0)
            local.targets = frame.to_local(r.targets);
        MembraneResult out = run_membrane(frame.local(mesh), local);
        const MatrixXd q = out.positions;
        out.positions = frame.to_world(q);
        for (size_t i = 0; i < r.anchors.size(); ++i) {
            if (q.row(r.anchors[i]) == local.targets.row(i))
                out.positions.row(r.anchors[i]) = r.targets.row(i);
        }
        require_finite_result(out.positions, "run_membrane", "a membrane position");
        return out;
    }
    WeightOptions w;
    w.weights = r.weights;
    if (r.region)
        return membrane_in_region(mesh, r.region->first, r.region->second, w);
    if (!r.anchors.empty()) {
        MembraneResult out;
        out.positions = membrane(mesh, r.anchors, r.targets, w);
        out.fixed = r.anchors;
        std::sort(out.fixed.begin(), out.fixed.end());
        return out;
    }
    return membrane_sampled(mesh, r.count, r.random_seed, w);
}

ParameterizationResult run_parameterization(const Mesh& mesh, const ParameterizeRequest& r) {
    if (r.second && r.method != ParameterizationMethod::SquareCut) {
        throw InvalidInputException(std::string("run_parameterization: a cut edge is for the "
                                                "square cut, not ") +
                                    to_string(r.method));
    }
    // uv does not depend on the mesh's position or size: computed in its frame (frame.h).
    if (const GeometryFrame frame = frame_of(mesh); !frame.identity())
        return run_parameterization(frame.local(mesh), r);
    switch (r.method) {
        case ParameterizationMethod::SquareCut:
            return square_cut_parameterization(mesh, r.vertex, r.second);
        case ParameterizationMethod::Harmonic: {
            HarmonicOptions h;
            h.weights = r.weights;
            h.shape = r.boundary;
            h.cut_center = r.vertex;
            return harmonic_parameterization(mesh, h);
        }
        case ParameterizationMethod::Lscm: {
            LscmOptions l;
            l.cut_center = r.vertex;
            return lscm_parameterization(mesh, l);
        }
    }
    throw InvalidInputException("run_parameterization: no definition for method " +
                                std::to_string(static_cast<int>(r.method)));
}

int eigenvector_field_count(int index, int num_vertices) {
    if (index < 0 || index >= num_vertices) {
        throw InvalidInputException("eigenvector field: index " + std::to_string(index) +
                                    " is out of range (the mesh has " +
                                    std::to_string(num_vertices) + " vertices, so 0.." +
                                    std::to_string(num_vertices - 1) + ")");
    }
    // index < num_vertices <= INT_MAX, so index + 1 does not overflow.
    return std::min(num_vertices, std::max(index + 1, 10));
}

FieldResult compute_field(const Mesh& mesh, const FieldRequest& r) {
    FieldResult out;
    switch (r.kind) {
        case FieldKind::None:
            break;
        case FieldKind::MeanCurvature:
            out.values = mean_curvature(mesh);
            break;
        case FieldKind::SignedMeanCurvature:
            out.values = signed_mean_curvature(mesh);
            break;
        case FieldKind::NaiveCurvature:
            out.values = naive_mean_curvature(mesh);
            break;
        case FieldKind::Function:
            if (r.function_values) {
                WeightOptions w;
                w.weights = r.weights;
                out.values = r.interpolate ? interpolate_function(mesh, *r.function_values, w)
                                           : *r.function_values;
            }
            break;
        case FieldKind::Eigenvector: {
            SpectralOptions s;
            s.weights.weights = r.weights;
            s.generalized = true;
            s.count = eigenvector_field_count(r.eigen_index, mesh.num_vertices());
            s.budget = r.spectral_budget;
            s.progress = r.progress;
            const SpectralResult spectrum = laplacian_eigenpairs(mesh, s);
            if (r.eigen_index >= spectrum.vectors.cols()) {
                throw SolverException("compute_field: the eigensolver returned " +
                                      std::to_string(spectrum.vectors.cols()) +
                                      " eigenvectors, not the " +
                                      std::to_string(r.eigen_index + 1) + " asked for");
            }
            out.values = spectrum.vectors.col(r.eigen_index);
            out.eigenvalues = spectrum.values;
            break;
        }
        case FieldKind::Distortion:
            if (r.uv && r.uv_faces && mesh.has_polygons() && *r.uv_faces == mesh.faces()) {
                // A polygon mesh mapped whole: per polygon.
                out.values =
                    vertex_angle_distortion(mesh, parameterization_distortion(mesh, *r.uv));
            } else if (r.uv && r.uv_faces) {
                // Over the chart's faces only: a cut's faces overlap the chart and are not mapped.
                const Mesh chart(mesh.positions(), *r.uv_faces);
                out.values =
                    vertex_angle_distortion(chart, parameterization_distortion(chart, *r.uv));
            } else if (r.uv) {
                out.values =
                    vertex_angle_distortion(mesh, parameterization_distortion(mesh, *r.uv));
            }
            break;
    }
    return out;
}

}  // namespace lapedit
