#pragma once

//! \file The command line of the seed program `lap` ("Program Usage" table of the first source
//! document), flag for flag, plus lapedit's additions. Parsing only: no mesh is read here.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace lapedit::lap {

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
    std::string texture_image, texture_coords;
    bool membrane = false;
    bool membrane_color = false;
    bool no_interp = false;
    bool draw_reds = false;
    std::string spectral;                 //!< -spectral name → namevalues.txt, namevectors.txt
    bool umbrella = false;                //!< -umbrella; the default is cotangent weights
    std::optional<double> anchor_weight;  //!< -anchor_weight w: 1 (seed), 1000 (ROI handle)
    // Additions of the Laplacian toolkit.
    std::optional<std::pair<int, double>> roi;  //!< -roi centerID radius
    bool handle_as_boundary = false;            //!< -roi_handle_boundary
    unsigned seed = 1;                          //!< -seed n (random membrane anchors)
    std::optional<int> eigs;                    //!< -eigs K; -1 means all
    bool mass = false;                          //!< -mass: generalized eigenproblem
    std::optional<int> spectral_filter_k;       //!< -spectral_filter K out.off
    std::string spectral_filter_out;
    std::string dump_matrices;                      //!< -dump_matrices dir
    std::string method = "laplacian";               //!< -method laplacian|bilaplacian|arap
    int iterations = 10;                            //!< -iterations k (ARAP)
    bool hard = false;                              //!< -hard: anchors as hard constraints
    std::string param_method = "seed";              //!< -param_method seed|harmonic|lscm
    std::optional<std::pair<int, int>> param_edge;  //!< -param_edge v1 v2 (second document)
    std::string param_boundary = "square";          //!< -param_boundary square|circle
    std::uint64_t max_input_bytes = std::uint64_t{1} << 30;  //!< -max_input_mb n
};

//! Parses argv (without argv[0]). The first argument that is not a flag is the input mesh.
//! \throw InvalidInputException naming the flag and what it expects, for an unknown flag, a
//! missing or non-numeric value, or a value out of its range.
LapOptions parse_lap_options(const std::vector<std::string>& args);

//! The usage text (every flag, one line each).
std::string lap_usage();

}  // namespace lapedit::lap
