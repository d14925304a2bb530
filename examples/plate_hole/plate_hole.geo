// Rectangle 2 x 1 with a circular hole of radius r at its centre.
// plate_hole.msh (the mesh of plate_hole.toml) was made, in this folder, by
//   gmsh -2 -format msh41 plate_hole.geo -o plate_hole.msh
// (Gmsh 4.8.4; the command gives the committed file byte for byte).
// Groups: surface "plate", curves "left", "right". The reader's tests use the same geometry
// (tests/data/plate_hole.geo, meshed there in MSH 4.1 and 2.2, with and without -save_all).
r = 0.25;
lc = 0.1;
Point(1) = {0, 0, 0, lc};
Point(2) = {2, 0, 0, lc};
Point(3) = {2, 1, 0, lc};
Point(4) = {0, 1, 0, lc};
Point(5) = {1, 0.5, 0, lc};      // circle centre: used by Circle only, no element
Point(6) = {1 + r, 0.5, 0, lc};
Point(7) = {1, 0.5 + r, 0, lc};
Point(8) = {1 - r, 0.5, 0, lc};
Point(9) = {1, 0.5 - r, 0, lc};
Line(1) = {1, 2};
Line(2) = {2, 3};
Line(3) = {3, 4};
Line(4) = {4, 1};
Circle(5) = {6, 5, 7};
Circle(6) = {7, 5, 8};
Circle(7) = {8, 5, 9};
Circle(8) = {9, 5, 6};
Curve Loop(1) = {1, 2, 3, 4};
Curve Loop(2) = {5, 6, 7, 8};
Plane Surface(1) = {1, 2};
Physical Curve("left") = {4};
Physical Curve("right") = {2};
Physical Surface("plate") = {1};
