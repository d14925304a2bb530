// The cantilever of the paper's §6.1 (l = 1 m, h = 0.01 m) on an unstructured Gmsh mesh:
// 2442 nodes, about four triangles across the depth, slender enough that cond(K_ff) ~ 1e12.
// cantilever_gmsh.msh (the mesh of cantilever_gmsh.toml) was made, in this folder, by
//   gmsh -2 -format msh41 cantilever_gmsh.geo -o cantilever_gmsh.msh
// (Gmsh 4.8.4; the command gives the committed file byte for byte). The same file is
// tests/data/cantilever_gmsh_v41.msh, the static solver's test of its refinement; here a copy,
// so that the examples folder holds every file its decks read.
// Groups: surface "beam", curves "left", "right".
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
