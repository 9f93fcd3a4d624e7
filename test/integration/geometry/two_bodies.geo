// Two boxes that do not touch, one mesh: a file with several disconnected bodies.
SetFactory("OpenCASCADE");
DefineConstant[ size = 0.2 ];
Box(1) = {0, 0, 0, 1, 1, 1};
Box(2) = {2, 0, 0, 1, 0.5, 0.5};
Physical Surface("walls") = {1:12};
Physical Volume("solid") = {1, 2};
Mesh.MeshSizeMax = size;
Mesh.MeshSizeMin = size;
