// Brazilian disc (splitting tensile test): a disc of diameter 100 mm loaded across a
// diameter through two arcs of 10 degrees each, at the top and the bottom (the platens'
// contact strips, about 8.7 mm wide). The mesh used by disc.toml was made by
//   gmsh -2 -setnumber h 0.0025 disc.geo -format msh41 -o disc.msh
// (Gmsh 4.8.4; Frontal-Delaunay). Groups: surface "rock", curves "top_strip", "bottom_strip",
// "rim" (the rest of the boundary).
If (!Exists(h))
  h = 0.0025;
EndIf
R = 0.05;
a = 5 * Pi / 180;  // half the angle of a loading arc
Point(1) = {0, 0, 0, h};
Point(2) = {R * Sin(a), R * Cos(a), 0, h};
Point(3) = {-R * Sin(a), R * Cos(a), 0, h};
Point(4) = {-R * Sin(a), -R * Cos(a), 0, h};
Point(5) = {R * Sin(a), -R * Cos(a), 0, h};
Circle(1) = {2, 1, 3};  // top strip
Circle(2) = {3, 1, 4};  // left rim
Circle(3) = {4, 1, 5};  // bottom strip
Circle(4) = {5, 1, 2};  // right rim
Curve Loop(1) = {1, 2, 3, 4};
Plane Surface(1) = {1};
Physical Surface("rock") = {1};
Physical Curve("top_strip") = {1};
Physical Curve("bottom_strip") = {3};
Physical Curve("rim") = {2, 4};
Mesh.Algorithm = 6;  // Frontal-Delaunay: near-equilateral triangles
