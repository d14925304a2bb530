// A second-order mesh (6-node triangles, type 9): lsma must refuse it.
// Regenerate: gmsh -2 -format msh22 second_order.geo -o second_order_v22.msh
Mesh.ElementOrder = 2;
Point(1) = {0, 0, 0, 1};
Point(2) = {1, 0, 0, 1};
Point(3) = {0, 1, 0, 1};
Line(1) = {1, 2};
Line(2) = {2, 3};
Line(3) = {3, 1};
Curve Loop(1) = {1, 2, 3};
Plane Surface(1) = {1};
Physical Surface("tri") = {1};
