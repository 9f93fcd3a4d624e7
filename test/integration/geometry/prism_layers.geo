// A unit box: 4 layers of prisms on the floor (an extruded triangulated square, 0.1 thick)
// and tets above, conforming at z = 0.1: a mixed mesh like a boundary-layer mesh.
// gmsh -3 prism_layers.geo -setnumber size 0.1
DefineConstant[ size = 0.1 ];
lc = size;
Point(1) = {0, 0, 0, lc}; Point(2) = {1, 0, 0, lc}; Point(3) = {1, 1, 0, lc}; Point(4) = {0, 1, 0, lc};
Line(1) = {1, 2}; Line(2) = {2, 3}; Line(3) = {3, 4}; Line(4) = {4, 1};
Curve Loop(1) = {1, 2, 3, 4};
Plane Surface(1) = {1};
layer[] = Extrude {0, 0, 0.1} { Surface{1}; Layers{4}; Recombine; };
core[] = Extrude {0, 0, 0.9} { Surface{layer[0]}; };
Physical Surface("floor") = {1};
Physical Surface("top") = {core[0]};
Physical Surface("sides") = {layer[2], layer[3], layer[4], layer[5], core[2], core[3], core[4], core[5]};
Physical Volume("fluid") = {layer[1], core[1]};
