// A unit box of fluid with a tilted disc (r = 0.3, Physical Surface "disc") embedded at its
// centre: a curved free edge inside the volume.
// gmsh -3 disc_tilted.geo -setnumber size 0.1
SetFactory("OpenCASCADE");
DefineConstant[ size = 0.1 ];
Box(1) = {0, 0, 0, 1, 1, 1};
Disk(100) = {0.5, 0.5, 0.5, 0.3};
Rotate{ {1, 0, 0}, {0.5, 0.5, 0.5}, Pi / 6 } { Surface{100}; }
Rotate{ {0, 1, 0}, {0.5, 0.5, 0.5}, Pi / 9 } { Surface{100}; }
BooleanFragments{ Volume{1}; Delete; }{ Surface{100}; Delete; }
e = 1e-6;
Physical Surface("disc") = Surface In BoundingBox{0.15, 0.15, 0.15, 0.85, 0.85, 0.85};
Physical Surface("walls") = Abs(CombinedBoundary{ Volume{:}; });
Physical Volume("fluid") = Volume{:};
Mesh.MeshSizeMax = size;
Mesh.MeshSizeMin = size;
