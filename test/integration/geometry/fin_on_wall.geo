// A unit box of fluid with a fin (0.5 x 0.5, Physical Surface "fin") standing on the floor
// z = 0 in the plane x = 0.5: its bottom edge lies in the wall, the other three are free in the
// fluid, and two free edges end on the wall.
// gmsh -3 fin_on_wall.geo -setnumber size 0.1
SetFactory("OpenCASCADE");
DefineConstant[ size = 0.1 ];
Box(1) = {0, 0, 0, 1, 1, 1};
Point(101) = {0.5, 0.25, 0};
Point(102) = {0.5, 0.75, 0};
Point(103) = {0.5, 0.75, 0.5};
Point(104) = {0.5, 0.25, 0.5};
Line(101) = {101, 102};
Line(102) = {102, 103};
Line(103) = {103, 104};
Line(104) = {104, 101};
Curve Loop(100) = {101, 102, 103, 104};
Plane Surface(100) = {100};
BooleanFragments{ Volume{1}; Delete; }{ Surface{100}; Delete; }
e = 1e-6;
Physical Surface("fin") = Surface In BoundingBox{0.5 - e, 0.25 - e, -e, 0.5 + e, 0.75 + e, 0.5 + e};
Physical Surface("walls") = Abs(CombinedBoundary{ Volume{:}; });
Physical Volume("fluid") = Volume{:};
Mesh.MeshSizeMax = size;
Mesh.MeshSizeMin = size;
