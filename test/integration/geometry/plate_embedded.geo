// A unit box of fluid with a square plate (0.5 x 0.5, Physical Surface "plate") embedded at
// x = 0.5: its edges are free inside the volume.
// gmsh -3 plate_embedded.geo -setnumber size 0.15
SetFactory("OpenCASCADE");
DefineConstant[ size = 0.15 ];
Box(1) = {0, 0, 0, 1, 1, 1};
Rectangle(100) = {0.25, 0.25, 0.5, 0.5, 0.5};
BooleanFragments{ Volume{1}; Delete; }{ Surface{100}; Delete; }
e = 1e-6;
Physical Surface("plate") = Surface In BoundingBox{0.25 - e, 0.25 - e, 0.5 - e, 0.75 + e, 0.75 + e, 0.5 + e};
Physical Surface("walls") = Abs(CombinedBoundary{ Volume{:}; });
Physical Volume("fluid") = Volume{:};
Mesh.MeshSizeMax = size;
Mesh.MeshSizeMin = size;
