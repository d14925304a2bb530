// Dynamic compact tension specimen (paper §6.4, after Ozbolt et al.), lsma example and
// the geometry of `lsma verify ct`. Units: m. Every assumption the paper leaves open is
// a parameter here and is listed in docs/fracture.md:
//  - the notch runs from the middle of the top edge down the centre line; its end is a
//    half circle of the notch's half width (so the crack starts at one point, the notch
//    tip at (0.1, 0.136), instead of at the two corners of a square end);
//  - the sleeves act through two steel plates bonded to the notch flanks at the top
//    (5 mm thick, 30 mm tall); the sleeve holds the inner face of the left plate and
//    drives the inner face of the right plate at constant speed (physical curves
//    "sleeve_fixed", "sleeve_loaded");
//  - concrete and steel are separate physical surfaces sharing the flank lines, so the
//    springs there are interface springs (bonded: they never break).
// The meshes (Gmsh 4.8.4; each command gives the committed file byte for byte):
//   gmsh -2 -setnumber h 0.0045 ct.geo -format msh41 -o ct_coarse.msh
//   gmsh -2 -setnumber h 0.00225 ct.geo -format msh41 -o ct_fine.msh
// and those of the mesh study (`lsma verify ct`, docs/fracture.md §4), which add
// -setnumber alg A (6 Frontal-Delaunay, the default; 5 Delaunay; 1 MeshAdapt) or
// -setnumber angle D (the geometry turned by D degrees about the centre, meshed anew):
//   gmsh -2 -setnumber h 0.0045 -setnumber alg 5 ct.geo -format msh41 -o ct_coarse_alg5.msh
//   gmsh -2 -setnumber h 0.0045 -setnumber alg 1 ct.geo -format msh41 -o ct_coarse_alg1.msh
//   gmsh -2 -setnumber h 0.0045 -setnumber angle 37 ct.geo -format msh41 -o ct_coarse_rot37.msh
//   gmsh -2 -setnumber h 0.00225 -setnumber alg 5 ct.geo -format msh41 -o ct_fine_alg5.msh
//   gmsh -2 -setnumber h 0.00225 -setnumber alg 1 ct.geo -format msh41 -o ct_fine_alg1.msh
If (!Exists(h))
  h = 0.0045;  // target spring length
EndIf
If (!Exists(alg))
  alg = 6;     // Gmsh's 2D algorithm: 6 Frontal-Delaunay, 5 Delaunay, 1 MeshAdapt
EndIf
If (!Exists(angle))
  angle = 0;   // the whole specimen turned by this many degrees about its centre
EndIf
W = 0.2;       // square side
a = 0.064;     // notch length from the top edge
w = 0.018;     // notch width
tp = 0.005;    // steel plate thickness
hp = 0.030;    // steel plate height (from the top edge down)
xc = W / 2;  r = w / 2;  yb = W - a + r;  // centre of the notch's round end

Point(1) = {0, 0, 0, h};
Point(2) = {W, 0, 0, h};
Point(3) = {W, W, 0, h};
Point(4) = {xc + r, W, 0, h};
Point(5) = {xc + r, W - hp, 0, h};
Point(6) = {xc + r, yb, 0, h};
Point(7) = {xc, yb, 0, h};          // arc centre
Point(8) = {xc, W - a, 0, h};       // notch tip
Point(9) = {xc - r, yb, 0, h};
Point(10) = {xc - r, W - hp, 0, h};
Point(11) = {xc - r, W, 0, h};
Point(12) = {0, W, 0, h};
// plates
Point(13) = {xc + r - tp, W - hp, 0, h};
Point(14) = {xc + r - tp, W, 0, h};
Point(15) = {xc - r + tp, W - hp, 0, h};
Point(16) = {xc - r + tp, W, 0, h};

Line(1) = {1, 2};
Line(2) = {2, 3};
Line(3) = {3, 4};
Line(4) = {4, 5};     // right flank, bonded to the right plate
Line(5) = {5, 6};
Circle(6) = {6, 7, 8};
Circle(7) = {8, 7, 9};
Line(8) = {9, 10};
Line(9) = {10, 11};   // left flank, bonded to the left plate
Line(10) = {11, 12};
Line(11) = {12, 1};
Curve Loop(1) = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11};
Plane Surface(1) = {1};

// right plate: 5 -> 4 is shared with the concrete
Line(12) = {5, 13};
Line(13) = {13, 14};  // inner face: the loaded sleeve
Line(14) = {14, 4};
Curve Loop(2) = {4, 12, 13, 14};
Plane Surface(2) = {2};
// left plate
Line(15) = {11, 16};
Line(16) = {16, 15};  // inner face: the fixed sleeve
Line(17) = {15, 10};
Curve Loop(3) = {9, 15, 16, 17};
Plane Surface(3) = {3};

If (angle != 0)
  Rotate {{0, 0, 1}, {W / 2, W / 2, 0}, angle * Pi / 180} { Surface{1, 2, 3}; }
EndIf

Physical Surface("concrete") = {1};
Physical Surface("steel") = {2, 3};
Physical Curve("sleeve_loaded") = {13};
Physical Curve("sleeve_fixed") = {16};
Physical Point("notch_tip") = {8};
Mesh.Algorithm = alg;
