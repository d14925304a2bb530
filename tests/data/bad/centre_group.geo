// A physical point on a circle centre, which no triangle uses: the node group would name a
// point that is not in the lattice, so lsma must refuse it.
// Regenerate: gmsh -2 -format msh41 centre_group.geo -o centre_group_v41.msh
lc = 0.5;
Point(1) = {0, 0, 0, lc};
Point(2) = {2, 0, 0, lc};
Point(3) = {2, 1, 0, lc};
Point(4) = {0, 1, 0, lc};
Point(5) = {1, 0.5, 0, lc};
Point(6) = {1.25, 0.5, 0, lc};
Point(7) = {0.75, 0.5, 0, lc};
Line(1) = {1, 2};
Line(2) = {2, 3};
Line(3) = {3, 4};
Line(4) = {4, 1};
Circle(5) = {6, 5, 7};
Circle(6) = {7, 5, 6};
Curve Loop(1) = {1, 2, 3, 4};
Curve Loop(2) = {5, 6};
Plane Surface(1) = {1, 2};
Physical Surface("plate") = {1};
Physical Point("centre") = {5};
