#include "dual/DualMesh.hpp"

#include "check/checks.hpp"
#include "core/Error.hpp"

namespace pd
{

void checkPrimalTopology(const PolyMesh& primal, const std::string& fileName)
{
    // A polyMesh read from disk may be anything; the dual walks faces and cells assuming they
    // close up, so what checkMesh calls topology errors are input errors here.
    const check::FaceVerticesReport vertices = check::checkFaceVertices(primal);
    if (vertices.failed)
        throw InputError(fileName, 0,
                         "face " + std::to_string(vertices.faces.front()) +
                             " has a vertex label out of range or repeated (a polyMesh face needs "
                             "distinct points)");
    for (label f = 0; f < primal.nFaces(); ++f)
        if (primal.faces.rowSize(f) < 3)
            throw InputError(fileName, 0,
                             "face " + std::to_string(f) + " has fewer than 3 vertices");
    for (label f = 0; f < primal.nInternalFaces(); ++f)
        if (primal.owner[f] == primal.neighbour[f])
            throw InputError(fileName, 0,
                             "internal face " + std::to_string(f) +
                                 " has the same cell on both sides");
    const check::CellsZipUpReport zipUp = check::checkCellsZipUp(primal);
    if (zipUp.failed || !zipUp.cells.empty())
        throw InputError(
            fileName, 0,
            "cell " + std::to_string(zipUp.cells.front()) +
                " is not closed: an edge of it is used by one or by more than two of its faces");
    const auto& cellFaces = primal.cellFaces();
    for (label c = 0; c < cellFaces.size(); ++c)
        if (cellFaces.rowSize(c) < 4)
            throw InputError(fileName, 0,
                             "cell " + std::to_string(c) + " has " +
                                 std::to_string(cellFaces.rowSize(c)) +
                                 " faces (a closed cell has at least 4)");
}

} // namespace pd
