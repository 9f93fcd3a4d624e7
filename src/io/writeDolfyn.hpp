#pragma once
// DOLFYN writer (../shared/formats/dolfyn.md, DOLFYN 0.527): the preprocessor's input NAME.vrt
// (vertices), NAME.cel (cells as 8 vertices, shapes by repetition), NAME.bnd (boundary faces,
// region), NAME.inp (region names) for meshes of tets, pyramids, prisms and hexes; and the solver's
// geometry NAME.dge (ASCII or gfortran-unformatted binary) for any mesh. A mesh beyond stock
// 0.527 (faces of more than 4 vertices, cells of more than 12 faces, 10 in ASCII) gets the
// n-gon layout of NAME.dge: sections `cfn:`/`fcn:` instead of `cf:`/`fc:` (README).
#include "mesh/PolyMesh.hpp"

#include <string>
#include <vector>

namespace pd
{

struct DolfynOptions
{
    bool binary = false;
};

struct DolfynReport
{
    std::vector<std::string> files; // written, in order
    label polyhedra = 0;            // cells that are not tet/pyramid/prism/hex (no .cel possible)
    bool ngon = false;              // NAME.dge written in the n-gon layout
    int faceLimit = 12;             // stock faces-per-cell limit for the chosen format
    label cellsWithNgonFaces = 0;   // cells having a face of more than 4 vertices
    label cellsOverFaceLimit = 0;   // cells of more than faceLimit faces
    label cellsOverSixFaces = 0;    // stock 0.527 warns "Unsupported feature" above 6
    int maxFaceVertices = 0;
    int maxCellFaces = 0;
    label namesTruncated = 0; // region names longer than DOLFYN's 32 characters
};

// Writes the files beside each other with prefix `name` (may contain a directory), every file
// under a temporary name first and all renamed into place at the end.
void writeDolfyn(const PolyMesh& mesh, const std::string& name, const DolfynOptions& options,
                 DolfynReport& report);

// What the tool tells the user: the files written, and warnings naming each stock 0.527 limit
// the mesh exceeds and by how many cells (lines without a trailing newline).
struct DolfynMessages
{
    std::vector<std::string> notes, warnings;
};
DolfynMessages describeDolfyn(const DolfynReport& report, const DolfynOptions& options);

} // namespace pd
