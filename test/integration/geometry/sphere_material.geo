// A sphere of a second material (core, r = 0.3) inside a unit box (fluid).
// gmsh -3 sphere_material.geo -setnumber size 0.12
SetFactory("OpenCASCADE");
DefineConstant[ size = 0.12 ];
Box(1) = {0, 0, 0, 1, 1, 1};
Sphere(2) = {0.5, 0.5, 0.5, 0.3};
BooleanFragments{ Volume{1}; Delete; }{ Volume{2}; Delete; }
e = 1e-6;
core() = Volume In BoundingBox{0.2 - e, 0.2 - e, 0.2 - e, 0.8 + e, 0.8 + e, 0.8 + e};
fluid() = Volume{:};
fluid() -= core();
Physical Surface("walls") = Abs(CombinedBoundary{ Volume{:}; });
Physical Volume("fluid") = fluid();
Physical Volume("core") = core();
Mesh.MeshSizeMax = size;
Mesh.MeshSizeMin = size;
