// A unit box: 4 layers of hexes on the floor (an extruded quad-meshed square, 0.1 thick), tets
// above, pyramids between the layers' top quads and the tets: a mixed hex, pyramid and tet mesh.
// gmsh -3 hex_layers.geo -setnumber size 0.1
DefineConstant[ size = 0.1 ];
lc = size;
Point(1) = {0, 0, 0, lc}; Point(2) = {1, 0, 0, lc}; Point(3) = {1, 1, 0, lc}; Point(4) = {0, 1, 0, lc};
Line(1) = {1, 2}; Line(2) = {2, 3}; Line(3) = {3, 4}; Line(4) = {4, 1};
Curve Loop(1) = {1, 2, 3, 4};
Plane Surface(1) = {1};
Recombine Surface{1}; // quads: the layers are hexes, and Gmsh puts pyramids under the tets
layer[] = Extrude {0, 0, 0.1} { Surface{1}; Layers{4}; Recombine; };
core[] = Extrude {0, 0, 0.9} { Surface{layer[0]}; };
Physical Surface("floor") = {1};
Physical Surface("top") = {core[0]};
Physical Surface("sides") = {layer[2], layer[3], layer[4], layer[5], core[2], core[3], core[4], core[5]};
Physical Volume("fluid") = {layer[1], core[1]};
