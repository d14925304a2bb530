// One surface put into two physical surfaces: lsma must refuse (one material per triangle).
// Regenerate: gmsh -2 -format msh41 two_surfaces.geo -o two_surfaces_v41.msh
//             gmsh -2 -format msh22 two_surfaces.geo -o two_surfaces_v22.msh
Point(1) = {0, 0, 0, 1};
Point(2) = {1, 0, 0, 1};
Point(3) = {0, 1, 0, 1};
Line(1) = {1, 2};
Line(2) = {2, 3};
Line(3) = {3, 1};
Curve Loop(1) = {1, 2, 3};
Plane Surface(1) = {1};
Physical Surface("a") = {1};
Physical Surface("b") = {1};
