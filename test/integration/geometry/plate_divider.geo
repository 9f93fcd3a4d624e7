// A unit box of fluid divided at x = 0.5 by an internal plate (Physical Surface "plate")
// that spans it from wall to wall: fluid on both sides, the plate a surface inside the volume.
// gmsh -3 plate_divider.geo -setnumber size 0.15
SetFactory("OpenCASCADE");
DefineConstant[ size = 0.15 ];
Box(1) = {0, 0, 0, 1, 1, 1};
Rectangle(100) = {0.5, 0, 0, 1, 1};
Rotate{ {0, 1, 0}, {0.5, 0, 0}, -Pi / 2 } { Surface{100}; }
BooleanFragments{ Volume{1}; Delete; }{ Surface{100}; Delete; }
e = 1e-6;
Physical Surface("plate") = Surface In BoundingBox{0.5 - e, -e, -e, 0.5 + e, 1 + e, 1 + e};
Physical Surface("walls") = Abs(CombinedBoundary{ Volume{:}; });
Physical Volume("fluid") = Volume{:};
Mesh.MeshSizeMax = size;
Mesh.MeshSizeMin = size;
