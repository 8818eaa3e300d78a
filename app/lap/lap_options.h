#pragma once

//! \file The command line of the seed program `lap` ("Program Usage" table of the first source
//! document), flag for flag, plus lapedit's additions. Parsing only: no mesh is read here.

#include <cstdint>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "engine/edit/document.h"
#include "engine/geometry/param/parameterization.h"

namespace lapedit::lap {

//! Throws InvalidInputException("lap: " + message): lap's own refusals name the program.
[[noreturn]] void fail(const std::string& message);

//! One `-anchor vertexID x y z`.
struct AnchorArg {
    int vertex = -1;
    double x = 0, y = 0, z = 0;
};

//! Everything `lap` was asked to do. Empty strings / nullopt mean "not given".
struct LapOptions {
    bool help = false;
    bool verbose = false;  //!< -v: timings of build, factorization and solve
    bool batch = false;    //!< -batch: no display, process and save
    std::string input_mesh;
    std::string output_mesh;
    std::string input_function;
    std::string output_function;
    std::string output_image;
    std::optional<std::pair<int, int>> image_size;  //!< -image_size W H (default 800 600)
    std::optional<double> empty_value;
    std::string curvature;        //!< -curvature file (cotangent mean curvature)
    std::string curvature_naive;  //!< -curvature_naive file (|δ| with umbrella weights)
    std::vector<AnchorArg> anchors;
    std::string parameterize;  //!< -parameterize file / `parameterize file`
    std::string distortion;    //!< -distortion file: per-vertex angle distortion of the uvs
    std::string texture_image, texture_coords;
    bool membrane = false;
    bool membrane_color = false;
    bool no_interp = false;
    bool draw_reds = false;
    std::string spectral;  //!< -spectral name → namevalues.txt, namevectors.txt
    //! The deformation options' flags (-umbrella, -cotangent, -anchor_weight, -hard,
    //! -roi_handle_boundary, -method, -iterations, -tolerance): their rows of
    //! deform_options() (engine/edit/deform_options.h) set them here.
    DeformSettings deform;
    //! -umbrella: deform.weights is uniform (every step's weights, not only the deformation's).
    bool umbrella = false;
    // Additions of the Laplacian toolkit.
    std::optional<std::pair<int, double>> roi;  //!< -roi centerID radius
    unsigned random_seed = 1;  //!< -seed n: random seed of the membrane's sampled fixed vertices
    std::optional<int> eigs;   //!< -eigs K; -1 means all
    bool mass = false;         //!< -mass: generalized eigenproblem
    std::optional<int> spectral_filter_k;  //!< -spectral_filter K out.off
    std::string spectral_filter_out;
    std::string dump_matrices;  //!< -dump_matrices dir
    //! -param_method square_cut|harmonic|lscm ("seed" is the square cut's old name)
    ParameterizationMethod param_method = ParameterizationMethod::SquareCut;
    std::optional<std::pair<int, int>> param_edge;           //!< -param_edge v1 v2 (square cut)
    BoundaryShape param_boundary = BoundaryShape::Square;    //!< -param_boundary square|circle
    std::uint64_t max_input_bytes = std::uint64_t{1} << 30;  //!< -max_input_mb n
    //! Every flag given, in its table spelling ("parameterize" is "-parameterize"), so that a
    //! flag given with its default value is still known to be given.
    std::set<std::string> given;
    std::optional<int> max_spectral_mb;       //!< -max_spectral_mb n (default: half the memory)
    std::optional<int> max_spectral_minutes;  //!< -max_spectral_minutes n (default 10)
};

//! Parses argv (without argv[0]). The first argument that is not a flag is the input mesh.
//! \throw InvalidInputException naming the flag and what it expects, for an unknown flag, a
//! missing or non-numeric value, a value out of its range, or a flag with values given twice
//! (except -anchor; a second input mesh included): the second would silently replace the first.
LapOptions parse_lap_options(const std::vector<std::string>& args);

//! The usage text (every flag, one line each).
std::string lap_usage();

}  // namespace lapedit::lap
