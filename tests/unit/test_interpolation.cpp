#include <cmath>
#include <fstream>
#include <limits>
#include <random>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "engine/geometry/core/exceptions.h"
#include "engine/geometry/io/field_io.h"
#include "engine/geometry/mesh/shapes.h"
#include "engine/geometry/operators/interpolation.h"
#include "tests/unit/support.h"

using namespace lapedit;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

WeightOptions interpolation_with(Weights w) {
    WeightOptions options;
    options.weights = w;
    return options;
}

bool on_grid_boundary(int id, int nx, int ny) {
    const int i = id % (nx + 1), j = id / (nx + 1);
    return i == 0 || j == 0 || i == nx || j == ny;
}

// Values of f at the boundary of grid(nx, ny) and NaN inside.
template <class F>
VectorXd boundary_values(const Mesh& mesh, int nx, int ny, F&& f) {
    VectorXd values = VectorXd::Constant(mesh.num_vertices(), kNaN);
    for (int v = 0; v < mesh.num_vertices(); ++v) {
        if (on_grid_boundary(v, nx, ny))
            values[v] = f(mesh.positions()(v, 0), mesh.positions()(v, 1));
    }
    return values;
}

// Two disjoint meshes in one.
Mesh two_components(const Mesh& a, const Mesh& b) {
    MatrixXd V(a.num_vertices() + b.num_vertices(), 3);
    V << a.positions(), b.positions().rowwise() + Eigen::RowVector3d(3, 0, 0);
    MatrixXi F(a.num_faces() + b.num_faces(), 3);
    F << a.faces(), b.faces().array() + a.num_vertices();
    return Mesh(V, F);
}

std::string interpolation_error_of(const Mesh& mesh, const VectorXd& values) {
    try {
        interpolate_function(mesh, values);
    } catch (const InvalidInputException& e) {
        return e.what();
    }
    return "no error";
}

}  // namespace

TEST(InterpolateFunction, is_linear_along_a_strip_with_known_ends) {
    // grid(n, 1): every vertex is on the boundary, whose normal is ±y there, so cotangent weights
    // make f = a + b·x harmonic at every strip vertex: the answer is the linear ramp.
    const int n = 20;
    const Mesh strip = grid(n, 1, 2.0, 0.1);
    VectorXd values = VectorXd::Constant(strip.num_vertices(), kNaN);
    for (const int j : {0, 1}) {
        values[j * (n + 1)] = 3.0;
        values[j * (n + 1) + n] = -1.0;
    }
    const VectorXd f = interpolate_function(strip, values, interpolation_with(Weights::Cotangent));
    for (int v = 0; v < strip.num_vertices(); ++v) {
        const double x = strip.positions()(v, 0);
        EXPECT_NEAR(f[v], 3.0 - 2.0 * x, 1e-12) << "vertex " << v;
    }
}

TEST(InterpolateFunction, reproduces_linear_and_quadratic_harmonics_on_a_grid) {
    // On grid() both weightings are stencils of ± pairs (5-point for cotangent, whose diagonal
    // weights vanish; 7-point with the split diagonal for uniform), whose second differences
    // annihilate a + bx + cy and x² − y² exactly.
    const int nx = 12, ny = 9;
    const Mesh mesh = grid(nx, ny, 1.2, 0.9);
    auto linear = [](double x, double y) { return 0.5 + 2.0 * x - 3.0 * y; };
    auto saddle = [](double x, double y) { return x * x - y * y; };
    for (const Weights w : {Weights::Uniform, Weights::Cotangent}) {
        const VectorXd a = interpolate_function(mesh, boundary_values(mesh, nx, ny, linear),
                                                interpolation_with(w));
        const VectorXd b = interpolate_function(mesh, boundary_values(mesh, nx, ny, saddle),
                                                interpolation_with(w));
        for (int v = 0; v < mesh.num_vertices(); ++v) {
            const double x = mesh.positions()(v, 0), y = mesh.positions()(v, 1);
            EXPECT_NEAR(a[v], linear(x, y), 1e-12) << to_string(w) << " vertex " << v;
            EXPECT_NEAR(b[v], saddle(x, y), 1e-12) << to_string(w) << " vertex " << v;
        }
    }
}

TEST(InterpolateFunction, cotangent_weights_reproduce_linear_functions_on_an_irregular_plane) {
    // Cotangent weights reproduce linear functions at interior vertices of any planar
    // triangulation, so jittering the interior keeps the answer exactly linear.
    const int n = 10;
    Mesh mesh = grid(n, n);
    MatrixXd V = mesh.positions();
    std::mt19937 random(7);
    std::uniform_real_distribution<double> jitter(-0.25 / n, 0.25 / n);
    for (int v = 0; v < mesh.num_vertices(); ++v) {
        if (!on_grid_boundary(v, n, n)) {
            V(v, 0) += jitter(random);
            V(v, 1) += jitter(random);
        }
    }
    mesh.set_positions(V);
    auto linear = [](double x, double y) { return -1.0 + 0.7 * x + 4.0 * y; };
    const VectorXd f = interpolate_function(mesh, boundary_values(mesh, n, n, linear),
                                            interpolation_with(Weights::Cotangent));
    for (int v = 0; v < mesh.num_vertices(); ++v)
        EXPECT_NEAR(f[v], linear(V(v, 0), V(v, 1)), 1e-12) << "vertex " << v;
}

TEST(InterpolateFunction, uniform_weights_equal_a_dense_solve_of_the_seven_point_stencil) {
    // The stencil written out from grid()'s triangulation (cells split along (i,j)-(i+1,j+1)),
    // not taken from the mesh: a harmonic function of the graph, solved densely.
    const int nx = 8, ny = 6;
    const Mesh mesh = grid(nx, ny);
    auto f = [](double x, double y) { return std::exp(x) * std::cos(2 * y) + x * x * x; };
    const VectorXd values = boundary_values(mesh, nx, ny, f);
    const int n = mesh.num_vertices();
    auto id = [&](int i, int j) { return j * (nx + 1) + i; };
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n, n);
    Eigen::VectorXd b = Eigen::VectorXd::Zero(n);
    for (int j = 0; j <= ny; ++j) {
        for (int i = 0; i <= nx; ++i) {
            const int v = id(i, j);
            if (on_grid_boundary(v, nx, ny)) {
                A(v, v) = 1;
                b[v] = values[v];
                continue;
            }
            const int stencil[6][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}, {1, 1}, {-1, -1}};
            A(v, v) = 6;
            for (const auto& s : stencil)
                A(v, id(i + s[0], j + s[1])) -= 1;
        }
    }
    const Eigen::VectorXd expected = A.partialPivLu().solve(b);
    const VectorXd got = interpolate_function(mesh, values, interpolation_with(Weights::Uniform));
    EXPECT_LT((got - expected).cwiseAbs().maxCoeff(), 1e-12);
    // Not a boundary copy: the interior is a genuine blend.
    EXPECT_GT((got - values.array().isNaN().select(0.0, values).matrix()).norm(), 1.0);
}

TEST(InterpolateFunction, equals_the_seeds_square_system_with_identity_rows) {
    // The seed's formulation: identity rows at known vertices, rows of I − D⁻¹W with zero
    // right-hand side elsewhere, solved densely. Checks the symmetric-form argument.
    const Mesh mesh = icosphere(2);
    std::mt19937 random(3);
    std::uniform_real_distribution<double> value(-2, 5);
    VectorXd values = VectorXd::Constant(mesh.num_vertices(), kNaN);
    for (int k = 0; k < 25; ++k)
        values[(k * 37) % mesh.num_vertices()] = value(random);
    for (const Weights w : {Weights::Uniform, Weights::Cotangent}) {
        Eigen::MatrixXd A = Eigen::MatrixXd(normalized_laplacian(mesh, interpolation_with(w)));
        Eigen::VectorXd b = Eigen::VectorXd::Zero(mesh.num_vertices());
        for (int v = 0; v < mesh.num_vertices(); ++v) {
            if (!std::isnan(values[v])) {
                A.row(v).setZero();
                A(v, v) = 1;
                b[v] = values[v];
            }
        }
        const Eigen::VectorXd expected = A.partialPivLu().solve(b);
        const VectorXd got = interpolate_function(mesh, values, interpolation_with(w));
        EXPECT_LT((got - expected).cwiseAbs().maxCoeff(), 1e-11) << to_string(w);
    }
}

TEST(InterpolateFunction, obeys_the_maximum_principle_on_a_random_mesh) {
    // A sphere with random radial noise; positive (uniform) weights.
    Mesh mesh = icosphere(3);
    std::mt19937 random(11);
    std::uniform_real_distribution<double> noise(0.8, 1.2), value(-10, 10);
    MatrixXd V = mesh.positions();
    for (int v = 0; v < V.rows(); ++v)
        V.row(v) *= noise(random);
    mesh.set_positions(V);
    VectorXd values = VectorXd::Constant(mesh.num_vertices(), kNaN);
    std::uniform_int_distribution<int> pick(0, mesh.num_vertices() - 1);
    for (int k = 0; k < 30; ++k)
        values[pick(random)] = value(random);
    const VectorXd f = interpolate_function(mesh, values, interpolation_with(Weights::Uniform));
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (int v = 0; v < f.size(); ++v) {
        if (!std::isnan(values[v])) {
            lo = std::min(lo, values[v]);
            hi = std::max(hi, values[v]);
        }
    }
    const Topology& t = mesh.topology();
    for (int v = 0; v < f.size(); ++v) {
        EXPECT_GE(f[v], lo - 1e-12);
        EXPECT_LE(f[v], hi + 1e-12);
        if (std::isnan(values[v])) {
            // The discrete mean value property: the neighbours' average, within their range.
            double sum = 0, nlo = std::numeric_limits<double>::infinity(), nhi = -nlo;
            for (const int u : t.neighbors(v)) {
                sum += f[u];
                nlo = std::min(nlo, f[u]);
                nhi = std::max(nhi, f[u]);
            }
            EXPECT_NEAR(f[v], sum / t.valence(v), 1e-11) << "vertex " << v;
            EXPECT_GE(f[v], nlo - 1e-12);
            EXPECT_LE(f[v], nhi + 1e-12);
        }
    }
}

TEST(InterpolateFunction, leaves_known_values_bitwise_unchanged) {
    const Mesh mesh = torus(24, 10);
    VectorXd values = VectorXd::Constant(mesh.num_vertices(), kNaN);
    for (int v = 0; v < mesh.num_vertices(); v += 7)
        values[v] = std::sin(0.1 * v) / 3.0 + 1e-9 * v;
    const VectorXd f = interpolate_function(mesh, values);
    for (int v = 0; v < mesh.num_vertices(); ++v) {
        if (!std::isnan(values[v]))
            EXPECT_EQ(f[v], values[v]) << "vertex " << v;
        else
            EXPECT_TRUE(std::isfinite(f[v])) << "vertex " << v;
    }
    // Everything known: returned as given.
    const VectorXd all = VectorXd::LinSpaced(mesh.num_vertices(), -1, 1);
    EXPECT_EQ(interpolate_function(mesh, all), all);
}

TEST(InterpolateFunction, several_columns_equal_one_at_a_time) {
    const Mesh mesh = icosphere(3);
    const int n = mesh.num_vertices();
    MatrixXd values = MatrixXd::Constant(n, 3, kNaN);
    for (int v = 0; v < n; v += 13) {
        values(v, 0) = v % 5;
        values(v, 1) = std::cos(v);  // same pattern as column 0: shares its factorization
    }
    for (int v = 0; v < n; v += 29)
        values(v, 2) = 0.01 * v;
    const MatrixXd X = interpolate_functions(mesh, values);
    for (int c = 0; c < 3; ++c) {
        const VectorXd one = interpolate_function(mesh, values.col(c));
        EXPECT_LT((X.col(c) - one).cwiseAbs().maxCoeff(), 1e-13) << "column " << c;
    }
    // The precompute / solve split gives the same answer, with many right-hand sides.
    std::vector<int> known;
    for (int v = 0; v < n; v += 13)
        known.push_back(v);
    HarmonicInterpolationData data;
    harmonic_interpolation_precompute(mesh, known, {}, data);
    MatrixXd Y(known.size(), 2);
    for (size_t i = 0; i < known.size(); ++i)
        Y.row(i) = values.row(known[i]).leftCols(2);
    EXPECT_LT((harmonic_interpolation_solve(data, Y) - X.leftCols(2)).cwiseAbs().maxCoeff(), 1e-13);
}

TEST(InterpolateFunction, rejects_bad_input_with_clear_messages) {
    const Mesh mesh = icosphere(1);
    const int n = mesh.num_vertices();
    EXPECT_NE(interpolation_error_of(mesh, VectorXd::Zero(n + 1)).find("expected 42 values"),
              std::string::npos);
    EXPECT_NE(interpolation_error_of(mesh, VectorXd::Constant(n, kNaN))
                  .find("no vertex has a known value"),
              std::string::npos);
    VectorXd inf = VectorXd::Constant(n, kNaN);
    inf[3] = std::numeric_limits<double>::infinity();
    EXPECT_NE(interpolation_error_of(mesh, inf).find("vertex 3 is infinite"), std::string::npos);

    const Mesh two = two_components(icosphere(1), cube(2));
    VectorXd values = VectorXd::Constant(two.num_vertices(), kNaN);
    values[0] = 1.0;
    const std::string message = interpolation_error_of(two, values);
    EXPECT_NE(message.find("interpolate_function: connected component 1"), std::string::npos)
        << message;
    EXPECT_NE(message.find("no known value"), std::string::npos) << message;
    values[n + 5] = 2.0;
    const VectorXd f = interpolate_function(two, values);
    EXPECT_NEAR(f[n + 20], 2.0, 1e-12);  // a component with one known value is constant
    EXPECT_NEAR(f[10], 1.0, 1e-12);

    MatrixXd columns = MatrixXd::Constant(two.num_vertices(), 2, 1.0);
    columns.col(1).setConstant(kNaN);
    columns(0, 1) = 0;
    try {
        interpolate_functions(two, columns);
        FAIL() << "a column with an unreachable component was accepted";
    } catch (const InvalidInputException& e) {
        EXPECT_NE(std::string(e.what()).find("column 1: connected component 1"), std::string::npos)
            << e.what();
    }

    HarmonicInterpolationData data;
    EXPECT_THROW(harmonic_interpolation_precompute(mesh, {}, {}, data), InvalidInputException);
    EXPECT_THROW(harmonic_interpolation_precompute(mesh, {2, 2}, {}, data), InvalidInputException);
    EXPECT_THROW(harmonic_interpolation_precompute(mesh, {99}, {}, data), InvalidInputException);
    harmonic_interpolation_precompute(mesh, {2, 7}, {}, data);
    EXPECT_THROW(harmonic_interpolation_solve(data, MatrixXd::Zero(3, 1)), InvalidInputException);
    EXPECT_THROW(harmonic_interpolation_solve(data, MatrixXd::Constant(2, 1, kNaN)),
                 InvalidInputException);
}

TEST(InterpolateFunction, isolated_vertices_need_a_value_of_their_own) {
    const Mesh sphere = icosphere(1);
    MatrixXd V(sphere.num_vertices() + 1, 3);
    V << sphere.positions(), Eigen::RowVector3d(5, 5, 5);
    const Mesh mesh(V, sphere.faces());
    VectorXd values = VectorXd::Constant(mesh.num_vertices(), kNaN);
    values[0] = 1.0;
    EXPECT_NE(interpolation_error_of(mesh, values).find("vertex 42"), std::string::npos)
        << interpolation_error_of(mesh, values);
    values[42] = 7.0;
    const VectorXd f = interpolate_function(mesh, values);
    EXPECT_EQ(f[42], 7.0);
    EXPECT_NEAR(f[5], 1.0, 1e-12);
}

TEST(InterpolateFunction, reads_the_seeds_function_file_with_an_empty_value) {
    // The seed's -input_function / -empty_value / -output_function round trip.
    const int n = 10;
    const Mesh strip = grid(n, 1, 1.0, 0.1);
    std::string text;
    for (int v = 0; v < strip.num_vertices(); ++v) {
        const int i = v % (n + 1);
        text += (i == 0 ? "2.5" : i == n ? "0.5" : "-1") + std::string("\n");
    }
    const std::string input = test::write_temp_file("strip_function.txt", text);
    const VectorXd given = read_vertex_function(input, strip.num_vertices(), -1.0);
    for (int v = 0; v < strip.num_vertices(); ++v) {
        const int i = v % (n + 1);
        EXPECT_EQ(std::isnan(given[v]), i != 0 && i != n) << "vertex " << v;
    }
    const VectorXd f = interpolate_function(strip, given);  // cotangent: linear along x
    const std::string output = test::temp_dir() + "/interpolated.txt";
    write_vertex_function(output, f);
    const VectorXd back = read_vertex_function(output, strip.num_vertices());
    EXPECT_EQ(back, f);  // full precision: bitwise
    for (int v = 0; v < strip.num_vertices(); ++v)
        EXPECT_NEAR(back[v], 2.5 - 2.0 * strip.positions()(v, 0), 1e-12);
}
