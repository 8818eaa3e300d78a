#pragma once

//! \file The Editor's background jobs (membrane, parameterization, field): each translates the
//! document and its command into a request of engine/edit/operations.h, the definitions `lap`
//! calls too, and packs the result for the UI thread.

#include <memory>
#include <string>
#include <vector>

#include "engine/edit/commands.h"
#include "engine/edit/document.h"
#include "engine/edit/operations.h"

namespace lapedit {

struct PendingWork;  // the Editor's record of work in flight (job_runner.h)

//! What a background job hands back to the UI thread.
struct JobOutput {
    enum class Kind { Positions, Parameterization, Field } kind = Kind::Field;
    std::shared_ptr<const MatrixXd> positions, normals, uv;
    std::shared_ptr<const MatrixXi> uv_faces;
    std::shared_ptr<const std::vector<int>> fixed;
    std::shared_ptr<const VectorXd> field, eigenvalues;
    std::shared_ptr<const DistortionReport> distortion;
    std::string error;
    //! The work it finishes (set by the runner, whatever the job returned or threw).
    std::shared_ptr<PendingWork> work;
};

//! The request a `membrane` / `parameterize` command asks for on `doc` (validated commands);
//! `rest` is the document's rest pose, which its groups map (engine/edit/groups.h).
MembraneRequest membrane_request(const Document& doc, const MembraneCommand& command,
                                 const MatrixXd& rest);
ParameterizeRequest parameterize_request(const Document& doc, const ParameterizeCommand& command);
//! Why the membrane `command` asks for cannot be built on `doc` ("" when it can): the engine's
//! one rule, membrane_refusal (engine/edit/operations.h). apply_command refuses the command with
//! it; the Membrane panel greys its button out with it. Also refused: a membrane that fixes every
//! vertex (every vertex anchored, or a given `count` of at least #V), which would move nothing.
std::string membrane_command_refusal(const Mesh& rest, const Document& doc,
                                     const MembraneCommand& command);
//! The field `doc` shows (pointers into `doc`).
FieldRequest field_request(const Document& doc);

JobOutput membrane_job(const Mesh& rest, const Document& doc, const MembraneCommand& command);
JobOutput parameterize_job(const Mesh& rest, const Document& doc,
                           const ParameterizeCommand& command);
//! `budget` bounds the eigenvector field's eigensolve; `progress` hears it and cancels it.
JobOutput field_job(const Mesh& rest, const Document& doc,
                    const SpectralBudget& budget = default_spectral_budget(),
                    Progress* progress = nullptr);

}  // namespace lapedit
