#include "check/checks.hpp"

#include <algorithm>

namespace pd::check
{

CellShapesReport cellShapeStatistics(const PolyMesh& mesh)
{
    // checkMesh's cell matchers (hexMatcher, tetMatcher, ...) in its order, by face count, face
    // sizes and number of points; on closed cells these determine the shape.
    const labelCompactList& cellFaces = mesh.cellFaces();
    const labelCompactList& cellPoints = mesh.cellPoints();
    CellShapesReport r;
    for (label c = 0; c < cellFaces.size(); ++c)
    {
        const label nFaces = cellFaces.rowSize(c);
        const label nPoints = cellPoints.rowSize(c);
        label nTri = 0, nQuad = 0;
        for (label f : cellFaces[c])
        {
            const label n = mesh.faces.rowSize(f);
            nTri += n == 3;
            nQuad += n == 4;
        }
        ++r.cellsByFaces[nFaces];
        if (nFaces == 6 && nQuad == 6 && nPoints == 8)
            ++r.nHex;
        else if (nFaces == 4 && nTri == 4 && nPoints == 4)
            ++r.nTet;
        else if (nFaces == 5 && nTri == 4 && nQuad == 1 && nPoints == 5)
            ++r.nPyramid;
        else if (nFaces == 5 && nTri == 2 && nQuad == 3 && nPoints == 6)
            ++r.nPrism;
        else if (nFaces == 6 && nTri == 2 && nQuad == 4 && nPoints == 7)
            ++r.nWedge;
        else if (nFaces == 4 && nTri == 2 && nQuad == 2 && nPoints == 5)
            ++r.nTetWedge;
        else
        {
            ++r.nPolyhedra;
            ++r.polyhedraByFaces[nFaces];
        }
    }
    return r;
}

} // namespace pd::check
