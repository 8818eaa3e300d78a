// The same answer at any scale and any offset (engine/geometry/mesh/frame.h): every operator, solve
// and field of a mesh moved far from the origin or scaled to the ends of the double range is
// the unit mesh's, transformed. The reference of a moved mesh is the same quantized geometry
// moved back to the origin (x' = (x + T) − T is exact), since the moved input is rounded at
// ulp(T) already; positions near T are compared to 1e-9·diagonal + a few ulp(T).

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "engine/edit/editing_methods.h"
#include "engine/edit/editor.h"
#include "engine/edit/operations.h"
#include "engine/geometry/core/exceptions.h"
#include "engine/geometry/io/field_io.h"
#include "engine/geometry/io/io.h"
#include "engine/geometry/mesh/frame.h"
#include "engine/geometry/mesh/normals.h"
#include "engine/geometry/mesh/shapes.h"
#include "engine/geometry/operators/curvature.h"
#include "engine/geometry/operators/geodesic.h"
#include "engine/geometry/operators/interpolation.h"
#include "engine/geometry/operators/laplacian.h"
#include "engine/geometry/operators/spectral.h"
#include "tests/unit/lap_runner.h"
#include "tests/unit/support.h"

namespace lapedit {
namespace {

constexpr double kRelative = 1e-9;

Mesh with_positions(const Mesh& mesh, const MatrixXd& V) {
    Mesh m = mesh;
    m.set_positions(V);
    return m;
}

// The armadillo (a real scan, 26K vertices) centred at the origin with a unit diagonal.
const Mesh& unit_armadillo() {
    static const Mesh mesh = [] {
        const Mesh m = read_mesh(test::cgal_mesh_path("armadillo.off"));
        const Eigen::RowVector3d lo = m.positions().colwise().minCoeff();
        const Eigen::RowVector3d hi = m.positions().colwise().maxCoeff();
        const Eigen::RowVector3d centre = 0.5 * (lo + hi);
        MatrixXd V = m.positions().rowwise() - centre;
        V /= (hi - lo).norm();
        return with_positions(m, V);
    }();
    return mesh;
}

// One transform of the input: x·scale, or x + offset (all three coordinates).
struct Transform {
    const char* name;
    double scale = 1;
    double offset = 0;
};

#if defined(__SANITIZE_ADDRESS__)
// Under ASan every solve of the armadillo is several times slower: there the smallest scale and
// the largest offset make the same calls as all four, whose numbers the Release tree checks.
const Transform kTransforms[] = {{"x1e-150", 1e-150, 0}, {"+1e12", 1, 1e12}};
#else
const Transform kTransforms[] = {
    {"x1e-150", 1e-150, 0}, {"x1e150", 1e150, 0}, {"+1e6", 1, 1e6}, {"+1e12", 1, 1e12}};
#endif

MatrixXd apply(const Transform& t, const MatrixXd& V) {
    return t.offset != 0 ? MatrixXd(V.array() + t.offset) : MatrixXd(V * t.scale);
}

// The transformed mesh and the geometry its result is compared with: for an offset the same
// rounded positions moved back (exactly) to the origin, for a scale the unit mesh.
struct InvarianceCase {
    Mesh moved;
    Mesh reference;
};

InvarianceCase make_case(const Mesh& unit, const Transform& t) {
    const Mesh moved = with_positions(unit, apply(t, unit.positions()));
    if (t.offset == 0)
        return {moved, unit};
    return {moved, with_positions(unit, MatrixXd(moved.positions().array() - t.offset))};
}

// The largest difference of `got` from `want` mapped by the transform (positions: ×scale or
// +offset), relative to the reference's diagonal; `slack` absolute allowance (ulps of T).
double position_error(const MatrixXd& got, const MatrixXd& want, const Transform& t,
                      double diagonal) {
    const MatrixXd mapped = apply(t, want);
    const double unit = t.offset != 0 ? diagonal : diagonal * t.scale;
    const double ulp = t.offset != 0 ? 4 * (std::nextafter(2 * t.offset, 1e300) - 2 * t.offset) : 0;
    double worst = 0;
    for (Eigen::Index i = 0; i < got.size(); ++i) {
        const double d = std::abs(got.data()[i] - mapped.data()[i]);
        worst = std::max(worst, std::max(0.0, d - ulp) / unit);
    }
    return worst;
}

// max |got·factor − want| / max |want|: a field in its units (factor = scale^power).
double field_error(const VectorXd& got, const VectorXd& want, double factor) {
    return (got * factor - want).cwiseAbs().maxCoeff() / want.cwiseAbs().maxCoeff();
}

// Four anchors spread over the mesh: the vertices of least and greatest x and y; the first one
// is dragged by a tenth of the diagonal, the others stay.
std::vector<int> four_anchors(const Mesh& mesh) {
    const MatrixXd& V = mesh.positions();
    Eigen::Index a, b, c, d;
    V.col(0).minCoeff(&a);
    V.col(0).maxCoeff(&b);
    V.col(1).minCoeff(&c);
    V.col(1).maxCoeff(&d);
    return {int(d), int(a), int(b), int(c)};
}

MatrixXd invariance_targets_for(const Mesh& mesh, const std::vector<int>& anchors,
                                double diagonal) {
    MatrixXd T(anchors.size(), 3);
    for (size_t i = 0; i < anchors.size(); ++i)
        T.row(i) = mesh.positions().row(anchors[i]);
    T(0, 0) += 0.1 * diagonal;
    T(0, 2) += 0.05 * diagonal;
    return T;
}

struct MethodCase {
    const char* name;
    DeformSettings settings;
    bool roi = false;
};

std::vector<MethodCase> methods() {
    std::vector<MethodCase> m;
    m.push_back({"least_squares", {}});
    DeformSettings hard;
    hard.hard = true;
    m.push_back({"hard", hard});
    m.push_back({"roi", {}, true});
    DeformSettings bi;
    bi.method = DeformationMethod::Bilaplacian;
    m.push_back({"bilaplacian", bi, true});
    DeformSettings arap;
    arap.method = DeformationMethod::Arap;
    arap.iterations = 3;
    arap.tolerance = 0;
    m.push_back({"arap", arap});
    return m;
}

// The deformation of `mesh` by `method` with the four anchors at `T` (in mesh units); the ROI
// (for the methods with one) the geodesic disk of 0.3 diagonals around the dragged anchor.
MatrixXd deform(const Mesh& mesh, const MethodCase& method, const std::vector<int>& anchors,
                const MatrixXd& T, double diagonal, std::vector<int>* roi_out = nullptr) {
    std::vector<int> roi;
    std::vector<int> used = anchors;
    MatrixXd targets = T;
    if (method.roi) {
        roi = vertices_within(mesh, anchors[0], 0.3 * diagonal);
        if (roi_out)
            roi = *roi_out;
        used = {anchors[0]};
        targets = T.topRows(1);
    }
    const StructureKey key = make_structure_key(method.settings, used, roi);
    return run_editing(mesh, key, targets, make_solve_values(method.settings));
}

TEST(Invariance, frame_is_identity_for_ordinary_meshes_and_exact_otherwise) {
    EXPECT_TRUE(frame_of(icosphere(2)).identity());
    EXPECT_TRUE(frame_of(unit_armadillo()).identity());
    EXPECT_TRUE(frame_of(grid(4, 4, 1e-5, 1e-5)).identity());
    for (const Transform& t : kTransforms) {
        const InvarianceCase c = make_case(unit_armadillo(), t);
        const GeometryFrame frame = frame_of(c.moved);
        ASSERT_FALSE(frame.identity()) << t.name;
        // Frame coordinates are the input moved and scaled without a rounding.
        const MatrixXd back = frame.to_world(frame.to_local(c.moved.positions()));
        EXPECT_EQ(back, c.moved.positions()) << t.name;
        const double d = frame.local(c.moved).bounding_box_diagonal();
        EXPECT_GT(d, 0.7) << t.name;
        EXPECT_LT(d, 1.5) << t.name;
    }
}

TEST(Invariance, armadillo_deforms_the_same_by_every_method_at_every_scale_and_offset) {
    const Mesh& unit = unit_armadillo();
    const std::vector<int> anchors = four_anchors(unit);
    for (const MethodCase& method : methods()) {
        // The reference ROI, shared by every transform: the geodesic disk is a discrete choice
        // which rounding at its rim must not change between the cases compared.
        std::vector<int> roi =
            method.roi ? vertices_within(unit, anchors[0], 0.3) : std::vector<int>();
        for (const Transform& t : kTransforms) {
            SCOPED_TRACE(std::string(method.name) + " " + t.name);
            const InvarianceCase c = make_case(unit, t);
            const double diagonal = c.reference.bounding_box_diagonal();
            const MatrixXd T_ref = invariance_targets_for(c.reference, anchors, diagonal);
            const MatrixXd T = apply(t, T_ref);
            const MatrixXd want =
                deform(c.reference, method, anchors, T_ref, diagonal, method.roi ? &roi : nullptr);
            const MatrixXd got = deform(c.moved, method, anchors, T, diagonal * t.scale,
                                        method.roi ? &roi : nullptr);
            ASSERT_TRUE(got.allFinite());
            EXPECT_LT(position_error(got, want, t, diagonal), kRelative);
            // The edit moved something: the comparison is not of two rest poses.
            EXPECT_GT((want - c.reference.positions()).cwiseAbs().maxCoeff(), 1e-3 * diagonal);
        }
    }
}

TEST(Invariance, armadillo_curvature_at_every_scale_and_offset) {
    const Mesh& unit = unit_armadillo();
    for (const Transform& t : kTransforms) {
        SCOPED_TRACE(t.name);
        const InvarianceCase c = make_case(unit, t);
        // Mean curvature is 1 / length: ×scale maps it back.
        EXPECT_LT(field_error(mean_curvature(c.moved), mean_curvature(c.reference), t.scale),
                  kRelative);
        EXPECT_LT(field_error(signed_mean_curvature(c.moved), signed_mean_curvature(c.reference),
                              t.scale),
                  kRelative);
        // The seed's estimates are lengths.
        EXPECT_LT(field_error(naive_mean_curvature(c.moved), naive_mean_curvature(c.reference),
                              1 / t.scale),
                  kRelative);
        EXPECT_LT(
            field_error(vertex_areas(c.moved), vertex_areas(c.reference), 1 / (t.scale * t.scale)),
            kRelative);
        const MatrixXd N = vertex_normals(c.moved), N_ref = vertex_normals(c.reference);
        EXPECT_LT((N - N_ref).cwiseAbs().maxCoeff(), kRelative);
        EXPECT_LT((face_normals(c.moved) - face_normals(c.reference)).cwiseAbs().maxCoeff(),
                  kRelative);
    }
}

TEST(Invariance, armadillo_spectrum_at_every_scale_and_offset) {
    const Mesh& unit = unit_armadillo();
    SpectralOptions o;
    o.count = 6;
    o.generalized = true;
    for (const Transform& t : kTransforms) {
        SCOPED_TRACE(t.name);
        const InvarianceCase c = make_case(unit, t);
        const SpectralResult got = laplacian_eigenpairs(c.moved, o);
        const SpectralResult want = laplacian_eigenpairs(c.reference, o);
        ASSERT_EQ(got.values.size(), 6);
        // λ scales as 1 / size²; λ_0 = 0 is compared against the largest.
        const VectorXd mapped = got.values * (t.scale * t.scale);
        EXPECT_LT((mapped - want.values).cwiseAbs().maxCoeff() / want.values.maxCoeff(), kRelative);
        // M-orthonormal eigenvectors scale as 1 / size (the first nonconstant one, simple).
        EXPECT_LT(field_error(got.vectors.col(1), want.vectors.col(1), t.scale), 1e-7);
        // The standard problem (cotangent weights) does not see the scale at all.
        SpectralOptions standard = o;
        standard.generalized = false;
        const VectorXd s_got = laplacian_eigenpairs(c.moved, standard).values;
        const VectorXd s_want = laplacian_eigenpairs(c.reference, standard).values;
        EXPECT_LT((s_got - s_want).cwiseAbs().maxCoeff() / s_want.maxCoeff(), kRelative);
    }
}

TEST(Invariance, armadillo_parameterization_at_every_scale_and_offset) {
    const Mesh& unit = unit_armadillo();
    for (const ParameterizationMethod method :
         {ParameterizationMethod::Harmonic, ParameterizationMethod::Lscm}) {
        for (const Transform& t : kTransforms) {
            SCOPED_TRACE(std::string(to_string(method)) + " " + t.name);
            const InvarianceCase c = make_case(unit, t);
            ParameterizeRequest r;
            r.method = method;
            r.vertex = four_anchors(unit)[0];
            const ParameterizationResult got = run_parameterization(c.moved, r);
            const ParameterizationResult want = run_parameterization(c.reference, r);
            ASSERT_EQ(got.face_ids, want.face_ids);
            // uv is the same at every scale (unit square / normalized chart).
            EXPECT_LT((got.uv - want.uv).cwiseAbs().maxCoeff(), kRelative);
            const DistortionReport d = parameterization_distortion(c.moved, got);
            EXPECT_EQ(d.flipped, parameterization_distortion(c.reference, want).flipped);
        }
    }
}

TEST(Invariance, sphere_curvature_at_the_ends_of_the_double_range) {
    const Mesh sphere = icosphere(3);
    const double h = mean_curvature(sphere).mean();
    ASSERT_NEAR(h, 1.0, 0.05);
    for (const double s : {1e-300, 1e-160, 1e100, 1e150, 1e200, 1e300}) {
        SCOPED_TRACE(s);
        const Mesh m = with_positions(sphere, sphere.positions() * s);
        EXPECT_EQ(mollification(m).degenerate_faces, 0);
        const VectorXd H = mean_curvature(m);
        ASSERT_TRUE(H.allFinite());
        EXPECT_LT(field_error(H, mean_curvature(sphere), s), kRelative);
        // Lengths in world units, without overflow or underflow of their squares.
        EXPECT_NEAR(m.bounding_box_diagonal() / s, sphere.bounding_box_diagonal(), 1e-12);
        EXPECT_NEAR(m.mean_edge_length() / s, sphere.mean_edge_length(), 1e-12);
        // Normalized Laplacian rows sum to zero and need a positive weight sum: no refusal.
        EXPECT_NO_THROW(normalized_laplacian(m));
        // The display normals (the Editor's per-frame path) are the unit sphere's.
        VertexNormalsData data;
        vertex_normals_precompute(m, data);
        const MatrixXd N = vertex_normals(data, m.positions(), 1);
        EXPECT_LT((N - vertex_normals(sphere)).cwiseAbs().maxCoeff(), 1e-12);
    }
}

TEST(Invariance, sphere_spectrum_refuses_eigenvalues_beyond_the_double_range) {
    const Mesh m = with_positions(icosphere(2), icosphere(2).positions() * 1e-300);
    SpectralOptions o;
    o.count = 4;
    o.generalized = true;
    try {
        laplacian_eigenpairs(m, o);
        FAIL() << "eigenvalues of order 1e600 were returned";
    } catch (const InvalidInputException& e) {
        EXPECT_NE(std::string(e.what()).find("eigenvalue"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("beyond the largest double"), std::string::npos)
            << e.what();
    }
}

TEST(Invariance, sphere_moved_by_1e15_has_the_curvature_of_the_same_geometry_at_the_origin) {
    const Mesh sphere = icosphere(3);
    const Mesh moved = with_positions(sphere, MatrixXd(sphere.positions().array() + 1e15));
    const Mesh back = with_positions(sphere, MatrixXd(moved.positions().array() - 1e15));
    const VectorXd H = mean_curvature(moved), H_back = mean_curvature(back);
    EXPECT_LT(field_error(H, H_back, 1.0), kRelative);
    std::vector<double> sorted(H.data(), H.data() + H.size());
    std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
    // Not ~1e-15: L·X is computed in the frame, without cancellation.
    EXPECT_GT(sorted[sorted.size() / 2], 0.5);
}

TEST(Invariance, membrane_at_an_offset_is_the_membrane_at_the_origin_moved) {
    const Mesh sphere = icosphere(3);
    const Mesh moved = with_positions(sphere, MatrixXd(sphere.positions().array() + 1e12));
    const Mesh back = with_positions(sphere, MatrixXd(moved.positions().array() - 1e12));
    MembraneRequest r;
    r.count = 40;
    const MatrixXd got = run_membrane(moved, r).positions;
    const MatrixXd want = run_membrane(back, r).positions;
    const Transform t{"+1e12", 1, 1e12};
    EXPECT_LT(position_error(got, want, t, 2.0), kRelative);
}

TEST(Invariance, interpolation_of_huge_values_is_the_interpolation_of_their_scaled_values) {
    // The bar (202 vertices) with two painted vertices, as in the editor.
    const Mesh bar = read_mesh(test::source_path("assets/meshes/bar.off"));
    for (const double big : {1e300, 1e308, 1e-300}) {
        SCOPED_TRACE(big);
        VectorXd values = VectorXd::Constant(bar.num_vertices(), std::nan(""));
        values[0] = big;
        values[7] = 0.75 * big;
        VectorXd unit = values / big;
        const VectorXd got = interpolate_function(bar, values, {});
        // Values near 1e308 are solved scaled by a power of two, never overflowing to NaN.
        ASSERT_TRUE(got.allFinite());
        const VectorXd want = interpolate_function(bar, unit, {});
        EXPECT_LT(field_error(got, want, 1 / big), 1e-12);
        EXPECT_EQ(got[0], big);
        EXPECT_EQ(got[7], 0.75 * big);
    }
}

// `lap` goes through the same doors: a sphere of radius 1e-300 has curvature 1e300 (not 0: its
// faces are not degenerate in its frame), one of radius 1e150 is deformed (its weights do not
// overflow), the same as the unit sphere scaled.
TEST(Invariance, lap_gives_the_transformed_answer_for_a_tiny_and_a_huge_sphere) {
    const std::string dir = test::temp_dir();
    const Mesh sphere = icosphere(3);
    const std::string tiny = dir + "/tiny.off", huge = dir + "/huge.off", unit = dir + "/unit.off";
    write_mesh(with_positions(sphere, sphere.positions() * 1e-300), tiny);
    write_mesh(with_positions(sphere, sphere.positions() * 0x1p500), huge);
    write_mesh(sphere, unit);
    const test::LapRun c =
        test::lap_cli({"-batch", "-input_mesh", tiny, "-curvature", dir + "/H.txt"});
    ASSERT_EQ(c.code, 0) << c.err;
    EXPECT_EQ(c.err.find("degenerate"), std::string::npos) << c.err;
    // Read as plain numbers: curvature 1e300 is a valid output beyond what lapedit accepts
    // as input (values outside ±1e300 are refused by read_vertex_function).
    VectorXd H(sphere.num_vertices());
    {
        std::ifstream in(dir + "/H.txt");
        for (Eigen::Index i = 0; i < H.size(); ++i)
            ASSERT_TRUE(in >> H[i]) << "value " << i;
    }
    EXPECT_LT(field_error(H, mean_curvature(read_mesh(tiny)), 1.0), 1e-15);
    EXPECT_NEAR(H.mean() * 1e-300, 1.0, 0.05);

    // A power-of-two scale is exact, so the deformed sphere is the unit one's, scaled.
    const auto exact = [](double x) {
        char text[40];
        std::snprintf(text, sizeof text, "%.17g", x);
        return std::string(text);
    };
    const auto deformed = [&](const std::string& in, double s, const std::string& method) {
        const Mesh m = read_mesh(in);
        std::vector<std::string> args = {"-batch",         "-input_mesh", in,    "-output_mesh",
                                         dir + "/out.off", "-method",     method};
        for (const int v : {0, 5, 77}) {
            const Eigen::RowVector3d p = m.positions().row(v);
            const double dx = v == 0 ? 0.2 * s : 0.0;
            args.insert(args.end(), {"-anchor", std::to_string(v), exact(p.x() + dx), exact(p.y()),
                                     exact(p.z())});
        }
        const test::LapRun r = test::lap_cli(args);
        EXPECT_EQ(r.code, 0) << r.err;
        return read_mesh(dir + "/out.off").positions();
    };
    for (const std::string method : {"laplacian", "arap"}) {
        SCOPED_TRACE(method);
        const MatrixXd want = deformed(unit, 1.0, method);
        const MatrixXd got = deformed(huge, 0x1p500, method);
        EXPECT_LT((got * 0x1p-500 - want).cwiseAbs().maxCoeff(), kRelative);
        EXPECT_GT((want - sphere.positions()).cwiseAbs().maxCoeff(), 0.01);
    }
}

// The Editor (and so replay) goes through the same doors: a drag on a sphere of radius 2^400
// (exact) or moved by 1e12 is the drag on the unit sphere, transformed, for least squares and
// ARAP; its mean-curvature field is the unit sphere's in units (an all-zero field before).
TEST(Invariance, the_editor_gives_the_transformed_answer_at_any_scale_and_offset) {
    const Mesh sphere = icosphere(3);
    const int top = sphere.num_vertices() - 1;
    const auto session = [&](const Mesh& mesh, const std::string& method, double s) {
        Editor editor(mesh);
        editor.execute({{"type", "set_method"}, {"method", method}, {"iterations", 4}});
        editor.execute({{"type", "add_anchor"}, {"vertex", 0}, {"kind", "fixed"}});
        editor.execute({{"type", "add_anchor"}, {"vertex", top}, {"kind", "handle"}});
        const Vector3d p = mesh.positions().row(top).transpose();
        const Vector3d q = p + Vector3d(0.4 * s, 0.1 * s, 0);
        editor.execute(
            {{"type", "move_anchor"}, {"vertex", top}, {"position", {q.x(), q.y(), q.z()}}});
        editor.execute({{"type", "show_field"}, {"field", "mean_curvature"}});
        editor.finish();
        EXPECT_TRUE(editor.document().field_values);
        return std::make_pair(MatrixXd(*editor.document().positions),
                              VectorXd(*editor.document().field_values));
    };
    for (const std::string method : {"laplacian", "arap"}) {
        SCOPED_TRACE(method);
        const auto [X, H] = session(sphere, method, 1.0);
        EXPECT_GT((X - sphere.positions()).cwiseAbs().maxCoeff(), 0.05);
        // ×2^400: the input is exact, so the answer is the unit one's, scaled.
        const Mesh big = with_positions(sphere, sphere.positions() * 0x1p400);
        const auto [Xb, Hb] = session(big, method, 0x1p400);
        EXPECT_LT((Xb * 0x1p-400 - X).cwiseAbs().maxCoeff(), kRelative);
        ASSERT_TRUE(Hb.allFinite());
        EXPECT_LT(field_error(Hb, H, 0x1p400), kRelative);  // of the deformed shape
        // +1e12: against the same rounded sphere at the origin.
        const Mesh moved = with_positions(sphere, MatrixXd(sphere.positions().array() + 1e12));
        const Mesh back = with_positions(sphere, MatrixXd(moved.positions().array() - 1e12));
        const auto [Xm, Hm] = session(moved, method, 1.0);
        const MatrixXd Xo = session(back, method, 1.0).first;
        const Transform t{"+1e12", 1, 1e12};
        EXPECT_LT(position_error(Xm, Xo, t, 2.0), kRelative);
        // The deformed positions near T are rounded at ulp(T): the field is that of the
        // rounded shape, which is the same shape moved back to the origin exactly.
        const Mesh shape_back = with_positions(sphere, MatrixXd(Xm.array() - 1e12));
        EXPECT_LT(field_error(Hm, mean_curvature(shape_back), 1.0), kRelative);
    }
}

TEST(Invariance, no_output_file_holds_a_value_that_is_not_finite) {
    const std::string dir = test::temp_dir();
    const std::string f = dir + "/inf_function.txt";
    VectorXd v = VectorXd::Ones(4);
    v[2] = std::numeric_limits<double>::infinity();
    try {
        write_vertex_function(f, v, false);
        FAIL() << "an infinite value was written";
    } catch (const InvalidInputException& e) {
        EXPECT_NE(std::string(e.what()).find("vertex 2 is not finite"), std::string::npos)
            << e.what();
    }
    EXPECT_FALSE(std::filesystem::exists(f));
    v[2] = std::nan("");
    EXPECT_THROW(write_vertex_function(f, v, false), InvalidInputException);
    EXPECT_FALSE(std::filesystem::exists(f));
    // An unknown value where NaN means unknown (an input function, lap -no_interp).
    write_vertex_function(f, v);
    EXPECT_TRUE(std::filesystem::exists(f));

    const std::string uv = dir + "/nan_uv.txt";
    MatrixXd U = MatrixXd::Zero(3, 2);
    U(1, 1) = std::nan("");
    EXPECT_THROW(write_uv(uv, U), InvalidInputException);
    EXPECT_FALSE(std::filesystem::exists(uv));

    // Binary STL holds 32-bit floats: a mesh at 1e150 is refused, not written as infinities.
    const std::string stl = dir + "/huge.stl";
    const Mesh huge = with_positions(icosphere(1), icosphere(1).positions() * 1e150);
    try {
        write_mesh(huge, stl);
        FAIL() << "a 1e150 mesh was written to binary STL";
    } catch (const std::exception& e) {
        EXPECT_NE(std::string(e.what()).find("32-bit floats"), std::string::npos) << e.what();
    }
    EXPECT_FALSE(std::filesystem::exists(stl));
}

}  // namespace
}  // namespace lapedit
