#include "mesh/Addressing.hpp"

namespace pd
{

std::vector<label> compactUsedPoints(std::vector<Vec3>& points, std::span<const label> vertexLabels)
{
    const label nPoints = static_cast<label>(points.size());
    std::vector<label> newPoint(nPoints, NO_INDEX);
    for (label v : vertexLabels) newPoint[v] = 0;
    label nUsed = 0;
    for (label p = 0; p < nPoints; ++p)
        if (newPoint[p] == 0)
        {
            points[nUsed] = points[p];
            newPoint[p] = nUsed++;
        }
    points.resize(nUsed);
    return newPoint;
}

label removeUnusedPoints(PolyMesh& mesh)
{
    // Points no face uses would become dual cells without faces. Used points keep their
    // order, so a mesh without unused points is left exactly as it is.
    const label nPoints = mesh.nPoints();
    const std::vector<label> newPoint = compactUsedPoints(mesh.points, mesh.faces.values);
    if (mesh.nPoints() == nPoints) return 0;
    for (label& v : mesh.faces.values) v = newPoint[v];
    mesh.clearDerived();
    return nPoints - mesh.nPoints();
}

} // namespace pd
