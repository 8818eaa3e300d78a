#include "engine/edit/jobs/jobs.h"

#include <cmath>
#include <string>

#include "engine/edit/deformers.h"
#include "engine/edit/groups.h"
#include "engine/geometry/core/exceptions.h"
#include "engine/geometry/mesh/frame.h"
#include "engine/geometry/mesh/normals.h"

namespace lapedit {
namespace {

Mesh with_positions(const Mesh& rest, const Document& doc) {
    Mesh m = rest;
    if (doc.positions)
        m.set_positions(*doc.positions);
    return m;
}

}  // namespace

MembraneRequest membrane_request(const Document& doc, const MembraneCommand& c,
                                 const MatrixXd& rest) {
    MembraneRequest r;
    r.weights = doc.deform.weights;
    if (c.center) {
        r.region = std::pair{*c.center, c.radius->value};
    } else if (doc.has_constraints()) {
        for (const Anchor& a : constraint_anchors(doc, rest))
            r.anchors.push_back(a.vertex);
        r.targets = anchor_targets(doc, rest);
    }
    r.count = c.count.value_or(kDefaultMembraneSamples);
    // command_from_json checked the seed is in [0, INT_MAX]; read as signed, then widen.
    r.random_seed = static_cast<unsigned>(c.seed.value_or(MembraneCommand::kDefaultSeed));
    return r;
}

std::string membrane_command_refusal(const Mesh& rest, const Document& doc,
                                     const MembraneCommand& c) {
    const MembraneRequest r = membrane_request(doc, c, document_rest(doc, rest));
    // Every vertex fixed: the membrane would move nothing. (Only a count the command gives: the
    // default's 100 samples on a smaller mesh are `lap -membrane`'s, which has no count.)
    const int n = rest.num_vertices();
    if (!r.region && static_cast<int>(r.anchors.size()) >= n && n > 0)
        return "every vertex is anchored, so the membrane would move nothing";
    // count and seed choose random fixed vertices; over a region or with anchors those are
    // fixed instead, so the numbers would be recorded without meaning anything.
    if ((r.region || !r.anchors.empty()) && (c.count || c.seed)) {
        return std::string("\"count\" and \"seed\" pick random fixed vertices, but this ") +
               "membrane fixes " +
               (r.region ? "the border of its region (\"center\")" : "the anchors") +
               ": leave them out";
    }
    if (!r.region && r.anchors.empty() && c.count && r.count >= n) {
        return "\"count\" " + std::to_string(r.count) + " fixes every one of the mesh's " +
               std::to_string(n) + " vertices, so the membrane would move nothing (give fewer)";
    }
    return membrane_refusal(rest, r);
}

ParameterizeRequest parameterize_request(const Document& doc, const ParameterizeCommand& c) {
    ParameterizeRequest r;
    r.method = c.method.value;
    r.weights = doc.deform.weights;
    r.vertex = c.vertex.value_or(0);
    if (c.edge) {
        r.vertex = (*c.edge)[0];
        r.second = (*c.edge)[1];
    }
    if (c.boundary)
        r.boundary = c.boundary->value;
    return r;
}

FieldRequest field_request(const Document& doc) {
    FieldRequest r;
    r.kind = doc.field.kind;
    r.weights = doc.deform.weights;
    r.eigen_index = doc.field.eigen_index;
    r.interpolate = doc.field.interpolate;
    r.function_values = doc.function_values.get();
    r.uv = doc.uv.get();
    r.uv_faces = doc.uv_faces.get();
    return r;
}

JobOutput membrane_job(const Mesh& rest, const Document& doc, const MembraneCommand& c) {
    const MembraneResult r =
        run_membrane(with_positions(rest, doc), membrane_request(doc, c, document_rest(doc, rest)));
    JobOutput out;
    out.kind = JobOutput::Kind::Positions;
    out.positions = std::make_shared<MatrixXd>(r.positions);
    Mesh moved = rest;
    moved.set_positions(r.positions);
    out.normals = std::make_shared<MatrixXd>(vertex_normals(moved));
    out.fixed = std::make_shared<const std::vector<int>>(r.fixed);
    return out;
}

JobOutput parameterize_job(const Mesh& rest, const Document& doc, const ParameterizeCommand& c) {
    const Mesh mesh = with_positions(rest, doc);
    const ParameterizationResult r = run_parameterization(mesh, parameterize_request(doc, c));
    require_finite_result(r.uv, "parameterize", "a uv coordinate");
    JobOutput out;
    out.kind = JobOutput::Kind::Parameterization;
    out.uv = std::make_shared<MatrixXd>(r.uv);
    out.uv_faces = std::make_shared<MatrixXi>(r.faces);
    out.distortion = std::make_shared<DistortionReport>(parameterization_distortion(mesh, r));
    return out;
}

JobOutput field_job(const Mesh& rest, const Document& doc, const SpectralBudget& budget,
                    Progress* progress) {
    FieldRequest request = field_request(doc);
    request.spectral_budget = budget;
    request.progress = progress;
    FieldResult r = compute_field(with_positions(rest, doc), request);
    // Unknown values (NaN) only in a painted function shown without interpolation.
    const bool unknowns = doc.field.kind == FieldKind::Function && !doc.field.interpolate;
    for (Eigen::Index i = 0; i < r.values.size(); ++i) {
        if (std::isinf(r.values[i]) || (std::isnan(r.values[i]) && !unknowns)) {
            throw InvalidInputException(std::string("field (") + to_string(doc.field.kind) +
                                        "): the value at vertex " + std::to_string(i) +
                                        " is not finite");
        }
    }
    JobOutput out;
    out.kind = JobOutput::Kind::Field;
    if (r.values.size())
        out.field = std::make_shared<VectorXd>(std::move(r.values));
    if (r.eigenvalues)
        out.eigenvalues = std::make_shared<VectorXd>(std::move(*r.eigenvalues));
    return out;
}

}  // namespace lapedit
