#pragma once

//! \file One definition of each operation besides deformation that `lap` and the editor both
//! run: the membrane, the parameterizations (square cut, harmonic, LSCM) and the fields
//! (curvatures, the painted function, eigenvectors, distortion). `lap`'s steps and the editor's
//! background jobs (engine/edit/jobs/jobs.cpp) only translate their inputs into these requests, so
//! the same request gives the same bits in both.

#include <optional>
#include <vector>

#include "engine/edit/document.h"
#include "engine/geometry/core/progress.h"
#include "engine/geometry/deform/membrane.h"
#include "engine/geometry/operators/spectral.h"
#include "engine/geometry/param/distortion.h"
#include "engine/geometry/param/parameterization.h"

namespace lapedit {

//! A membrane: inside a geodesic disk if `region` is set, else through the anchors if any, else
//! through `count` random vertices drawn with `seed` (the first write-up's `-membrane`).
struct MembraneRequest {
    Weights weights = Weights::Cotangent;
    std::optional<std::pair<int, double>> region;  //!< centre vertex, radius (world units)
    std::vector<int> anchors;                      //!< #a fixed vertex ids
    MatrixXd targets;                              //!< #a by 3 where they are fixed
    int count = kDefaultMembraneSamples;
    unsigned random_seed = 1;
};

//! Why `request` builds no membrane on `mesh`, "" when it does: over the anchors, or over the
//! samples drawn with its seed, a connected component holding a single fixed vertex would
//! collapse onto it (membrane_fixed_refusal). One rule for every door: the editor refuses the
//! `membrane` command with it (apply_command, so `lapedit replay` too), its Membrane panel greys
//! the button out with it, and run_membrane (`lap -membrane`) throws it. A disk's membrane holds
//! its boundary ring and beyond, never a single vertex: "" (membrane_in_region checks the rest).
std::string membrane_refusal(const Mesh& mesh, const MembraneRequest& request);

//! \throw as membrane_in_region / membrane / membrane_sampled; InvalidInputException
//! "run_membrane: " + membrane_refusal for a membrane that would collapse.
MembraneResult run_membrane(const Mesh& mesh, const MembraneRequest& request);

//! A parameterization. `vertex` is the square cut's v1 (with `second` its v2) and the centre of
//! the disk harmonic maps and LSCM cut out of a closed mesh. The harmonic map uses `weights`
//! (the document's weights, `lap -umbrella`) and `boundary`; LSCM has a free boundary.
struct ParameterizeRequest {
    ParameterizationMethod method = ParameterizationMethod::SquareCut;
    Weights weights = Weights::Cotangent;
    int vertex = 0;
    std::optional<int> second;  //!< square cut only
    BoundaryShape boundary = BoundaryShape::Square;
};

//! \throw as square_cut_parameterization / harmonic_parameterization / lscm_parameterization,
//! and InvalidInputException for `second` with another method than the square cut.
ParameterizationResult run_parameterization(const Mesh& mesh, const ParameterizeRequest& request);

//! A per-vertex field.
struct FieldRequest {
    FieldKind kind = FieldKind::None;
    Weights weights = Weights::Cotangent;       //!< function interpolation, eigenvectors
    int eigen_index = 1;                        //!< Eigenvector: in [0, #V)
    bool interpolate = true;                    //!< Function: harmonic interpolation of the values
    const VectorXd* function_values = nullptr;  //!< Function: #V, NaN = unknown; null = none
    const MatrixXd* uv = nullptr;               //!< Distortion: #V by 2; null = none
    //! Distortion: the faces the parameterization kept (#kept by 3); null = every face.
    const MatrixXi* uv_faces = nullptr;
    //! Eigenvector: the most the eigensolve may cost (SpectralOptions::budget).
    SpectralBudget spectral_budget = default_spectral_budget();
    //! Hears the long steps (the eigensolve) and cancels them; null: none.
    Progress* progress = nullptr;
};

struct FieldResult {
    VectorXd values;                      //!< #V; empty for None or when there is no input
    std::optional<VectorXd> eigenvalues;  //!< Eigenvector: the computed spectrum, ascending
};

//! How many eigenpairs the eigenvector field computes for `index` on a #V-vertex mesh: at least
//! 10 (the spectrum plot), at least index + 1, at most #V.
//! \throw InvalidInputException if index is not in [0, #V).
int eigenvector_field_count(int index, int num_vertices);

//! \throw InvalidInputException for an eigenvector index outside [0, #V) (named), and as the
//! geometry functions (mean_curvature, laplacian_eigenpairs, ...).
FieldResult compute_field(const Mesh& mesh, const FieldRequest& request);

}  // namespace lapedit
