#pragma once

//! \file Meshes the project generates itself: test fixtures, assets and demo scenes.

#include "engine/geometry/mesh/mesh.h"

namespace lapedit {

//! Icosahedron subdivided `subdivisions` times (loop-style midpoints, projected on the sphere).
//! #V = 10·4^s + 2. Faces counter-clockwise seen from outside.
Mesh icosphere(int subdivisions, double radius = 1.0);

//! Regular grid of (nx+1) by (ny+1) vertices over [0,sx] by [0,sy] in the z = 0 plane,
//! each cell split into two triangles. Vertex (i, j) has id j·(nx+1) + i.
Mesh grid(int nx, int ny, double sx = 1.0, double sy = 1.0);

//! A grid strip over x in [0, length], z in [-width, 0] (nx by ny cells, vertex ids as grid())
//! carrying bx by by round bumps of height `bump` along +y, its upper side: the surface detail of
//! the rotation lesson (least squares keeps the bumps' orientation, ARAP turns them with the
//! handle).
Mesh bumpy_strip(int nx, int ny, double length = 4.0, double width = 1.0, int bx = 6, int by = 2,
                 double bump = 0.25);

//! Axis-aligned cube [-s/2, s/2]^3 with each face an n by n grid (welded seams).
Mesh cube(int n, double size = 1.0);

//! Torus around the z axis: major radius R, minor radius r, nu by nv vertices.
Mesh torus(int nu, int nv, double R = 1.0, double r = 0.35);

//! Closed box bar of length `length` along z with a square section, `segments` rings: the
//! classic bending benchmark.
Mesh bar(int segments, double length = 4.0, double width = 1.0);

//! The quad variants: the same vertices (ids and positions) as grid(), cube(), torus() and
//! bar(), whose triangles come in pairs (a b d) (a d c) of one cell, kept as the quads
//! (a b d c). Their fan triangulation is the triangle mesh's faces, in the same order.
Mesh quad_grid(int nx, int ny, double sx = 1.0, double sy = 1.0);
Mesh quad_cube(int n, double size = 1.0);
Mesh quad_torus(int nu, int nv, double R = 1.0, double r = 0.35);
Mesh quad_bar(int segments, double length = 4.0, double width = 1.0);
//! The quad sphere: quad_cube(n)'s vertices projected onto the sphere of `radius` around the
//! centre. 6n² quads.
Mesh quad_sphere(int n, double radius = 1.0);

}  // namespace lapedit
