// Two boxes sharing the face x = 1: fluid (x in [0, 1]) and solid (x in [1, 1.5]).
// gmsh -3 two_regions.geo -setnumber size 0.15
SetFactory("OpenCASCADE");
DefineConstant[ size = 0.15 ];
Box(1) = {0, 0, 0, 1, 1, 1};
Box(2) = {1, 0, 0, 0.5, 1, 1};
BooleanFragments{ Volume{1, 2}; Delete; }{}
e = 1e-6;
inlet() = Surface In BoundingBox{-e, -e, -e, e, 1 + e, 1 + e};
outlet() = Surface In BoundingBox{1.5 - e, -e, -e, 1.5 + e, 1 + e, 1 + e};
walls() = Abs(CombinedBoundary{ Volume{:}; });
walls() -= inlet();
walls() -= outlet();
Physical Surface("inlet") = inlet();
Physical Surface("outlet") = outlet();
Physical Surface("walls") = walls();
Physical Volume("fluid") = Volume In BoundingBox{-e, -e, -e, 1 + e, 1 + e, 1 + e};
Physical Volume("solid") = Volume In BoundingBox{1 - e, -e, -e, 1.5 + e, 1 + e, 1 + e};
Mesh.MeshSizeMax = size;
Mesh.MeshSizeMin = size;
