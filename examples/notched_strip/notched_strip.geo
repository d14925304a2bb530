// The meshes were made by
//   gmsh -2 -setnumber h 0.008 notched_strip.geo -format msh41 -o notched_strip_8mm.msh
//   gmsh -2 -setnumber h 0.004 notched_strip.geo -format msh41 -o notched_strip_4mm.msh
//   gmsh -2 -setnumber h 0.002 notched_strip.geo -format msh41 -o notched_strip_2mm.msh
// (Gmsh 4.8.4). Groups: surface "concrete", curves "left", "right".
// Notched strip: 200 x 50 mm, two opposite notches 5 mm deep, 1 mm wide at x = 100 mm: a
// 40 mm ligament between them, where the crack must run.
If (!Exists(h))
  h = 0.0025;
EndIf
L = 0.2; H = 0.05; a = 0.005; w = 0.001;
Point(1) = {0, 0, 0, h};
Point(2) = {L/2 - w/2, 0, 0, h};
Point(3) = {L/2 - w/2, a, 0, h};
Point(4) = {L/2 + w/2, a, 0, h};
Point(5) = {L/2 + w/2, 0, 0, h};
Point(6) = {L, 0, 0, h};
Point(7) = {L, H, 0, h};
Point(8) = {L/2 + w/2, H, 0, h};
Point(9) = {L/2 + w/2, H - a, 0, h};
Point(10) = {L/2 - w/2, H - a, 0, h};
Point(11) = {L/2 - w/2, H, 0, h};
Point(12) = {0, H, 0, h};
For k In {1:11}
  Line(k) = {k, k+1};
EndFor
Line(12) = {12, 1};
Curve Loop(1) = {1:12};
Plane Surface(1) = {1};
Physical Surface("concrete") = {1};
Physical Curve("left") = {12};
Physical Curve("right") = {6};
Mesh.Algorithm = 6;
