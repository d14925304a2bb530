// The cantilever of the paper's §6.1 (l = 1 m, h = 0.01 m) on an unstructured Gmsh mesh:
// 2442 nodes, about four triangles across the depth, slender enough that cond(K_ff) ~ 1e12
// (the static solver's refinement is tested on it, tests/statics/test_static_solver.cpp).
// Regenerate: gmsh -2 -format msh41 cantilever_gmsh.geo -o cantilever_gmsh_v41.msh
l = 1.0;
h = 0.01;
lc = 0.0025;
Point(1) = {0, 0, 0, lc};
Point(2) = {l, 0, 0, lc};
Point(3) = {l, h, 0, lc};
Point(4) = {0, h, 0, lc};
Line(1) = {1, 2};
Line(2) = {2, 3};
Line(3) = {3, 4};
Line(4) = {4, 1};
Curve Loop(1) = {1, 2, 3, 4};
Plane Surface(1) = {1};
Physical Curve("left") = {4};
Physical Curve("right") = {2};
Physical Surface("beam") = {1};
