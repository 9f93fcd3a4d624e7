// Channel with a cylinder, thesis 5.3.2 (after Sato & Kobayashi): 100 mm x 50 mm, cylinder
// d = 8 mm centred across the width at a quarter of the length, as a slab of thickness t.
// Lengths in metres.  Parameters (gmsh -setnumber NAME VALUE):
//   h      mesh size in the wake (the other sizes scale with it)
//   t      slab thickness (1 mm as the thesis' reference study)
//   layers 0: unstructured 3D tetrahedra (Gmsh's Delaunay mesher on the slab);
//          n > 0: the 2D triangle mesh extruded in n layers, each prism split into 3 tets
//   prisms 1 (with layers = n > 0): the extruded prisms kept whole (Recombine), not split
//   hex    1: quadrilaterals (recombined) extruded in one layer of hexahedra: the reference
//   bl     1: prism layers on the cylinder (the boundary layer) and the tet core of layers = 1
//          round them: the core's circle is at r + the layers' total thickness, its wall there
//          (triangles, the split prisms' faces) is extruded inwards along its normals in blN
//          graded layers (first height blH1 at the cylinder, ratio blQ) down to r, with
//          Recombine: prisms whose outer triangles are the tets' (a conforming interface)
// Patches: inlet (x = 0), outlet (x = 0.1), sides (y = 0, 0.05), frontBack (z = 0, t), cylinder.
DefineConstant[ h = 1e-3, t = 1e-3, layers = 1, hex = 0, prisms = 0,
                bl = 0, blN = 6, blH1 = 0.06e-3, blQ = 1.2 ];

L = 0.1; H = 0.05; xc = 0.025; yc = 0.025; r = 0.004;
rCore = r;        // radius of the circle in the 2D mesh: r, or r + the layers' thickness
If (bl)
    blT = 0;
    For i In {0:blN-1}
        blT = blT + blH1 * blQ^i;
    EndFor
    rCore = r + blT;
EndIf
hCyl = 0.5 * h;   // on the cylinder
hFar = 3 * h;     // away from cylinder and wake

Point(1) = {0, 0, 0}; Point(2) = {L, 0, 0}; Point(3) = {L, H, 0}; Point(4) = {0, H, 0};
Point(5) = {xc, yc, 0};
Point(6) = {xc + rCore, yc, 0}; Point(7) = {xc, yc + rCore, 0}; Point(8) = {xc - rCore, yc, 0}; Point(9) = {xc, yc - rCore, 0};
Line(1) = {1, 2}; Line(2) = {2, 3}; Line(3) = {3, 4}; Line(4) = {4, 1};
Circle(5) = {6, 5, 7}; Circle(6) = {7, 5, 8}; Circle(7) = {8, 5, 9}; Circle(8) = {9, 5, 6};
Curve Loop(1) = {1, 2, 3, 4};
Curve Loop(2) = {5, 6, 7, 8};
Plane Surface(1) = {1, 2};

// Sizes: fine on the cylinder (with bl: on the layers' outer circle), h in the wake box,
// growing to hFar elsewhere.
Field[1] = Distance; Field[1].CurvesList = {5, 6, 7, 8}; Field[1].NumPointsPerCurve = 200;
Field[2] = Threshold; Field[2].InField = 1; Field[2].SizeMin = hCyl; Field[2].SizeMax = hFar;
Field[2].DistMin = 0.5e-3; Field[2].DistMax = 12e-3;
Field[3] = Box; Field[3].VIn = h; Field[3].VOut = hFar;
Field[3].XMin = xc - 1.5 * r; Field[3].XMax = L; Field[3].YMin = yc - 2.5 * r; Field[3].YMax = yc + 2.5 * r;
Field[3].ZMin = -1; Field[3].ZMax = 1; Field[3].Thickness = 8e-3;
Field[4] = Min; Field[4].FieldsList = {2, 3};
Background Field = 4;
Mesh.MeshSizeExtendFromBoundary = 0;
Mesh.MeshSizeFromPoints = 0;
Mesh.MeshSizeFromCurvature = 0;

If (bl)
    Mesh.Algorithm = 6;
    out[] = Extrude {0, 0, t} { Surface{1}; Layers{1}; };
ElseIf (hex)
    Recombine Surface {1};
    Mesh.RecombinationAlgorithm = 1;  // Blossom
    Mesh.Algorithm = 6;               // (8, frontal-Delaunay for quads, crashes Gmsh 4.8 here)
    out[] = Extrude {0, 0, t} { Surface{1}; Layers{1}; Recombine; };
ElseIf (layers > 0 && prisms)
    Mesh.Algorithm = 6;
    out[] = Extrude {0, 0, t} { Surface{1}; Layers{layers}; Recombine; };
ElseIf (layers > 0)
    Mesh.Algorithm = 6;               // frontal-Delaunay triangles
    out[] = Extrude {0, 0, t} { Surface{1}; Layers{layers}; };
Else
    Mesh.Algorithm = 6;
    out[] = Extrude {0, 0, t} { Surface{1}; };
EndIf
// out[0] = top surface, out[1] = volume, out[2..] = lateral surfaces from curves 1..8
Physical Surface("inlet") = {out[5]};
Physical Surface("outlet") = {out[3]};
Physical Surface("sides") = {out[2], out[4]};
If (bl)
    // the layers: from the core's wall at rCore inwards (its normals point into the hole) to r,
    // the thickest layer first (cumulative heights, absolute); per extruded surface layer[] holds
    // its top (the cylinder wall), its volume and its 4 lateral surfaces, from its boundary
    // curves in order: the arc at z = 0, a radial plane, the arc at z = t, a radial plane
    one[] = {}; hs[] = {};
    acc = 0;
    For i In {blN-1:0:-1}
        one[] += 1;
        acc = acc + blH1 * blQ^i;
        hs[] += acc;
    EndFor
    layer[] = Extrude { Surface{out[6], out[7], out[8], out[9]}; Layers{ one[], hs[] }; Recombine; };
    wall[] = {}; annuli[] = {}; vols[] = {out[1]};
    For i In {0:3}
        wall[] += layer[6 * i];
        vols[] += layer[6 * i + 1];
        annuli[] += {layer[6 * i + 2], layer[6 * i + 4]};
    EndFor
    Physical Surface("cylinder") = {wall[]};
    Physical Surface("frontBack") = {1, out[0], annuli[]};
    Physical Volume("water") = {vols[]};
Else
    Physical Surface("cylinder") = {out[6], out[7], out[8], out[9]};
    Physical Surface("frontBack") = {1, out[0]};
    Physical Volume("water") = {out[1]};
EndIf
