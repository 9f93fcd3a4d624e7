#include "check/checks.hpp"

#include <algorithm>
#include <cmath>

namespace pd::check
{

CellDeterminantReport checkCellDeterminant(const PolyMesh& mesh)
{
    // primitiveMeshTools::cellDeterminant over internal faces only (boundary faces do not
    // connect the cell to anything), normalised so that a cube scores 1.
    const auto& S = mesh.faceAreas();
    const labelCompactList& cellFaces = mesh.cellFaces();
    const label nInternal = mesh.nInternalFaces();
    CellDeterminantReport r;
    double minDet = GREAT, sumDet = 0;
    for (label c = 0; c < cellFaces.size(); ++c)
    {
        double avgArea = 0;
        label n = 0;
        for (label f : cellFaces[c])
            if (f < nInternal)
            {
                avgArea += mag(S[f]);
                ++n;
            }
        double det = 0;
        if (n > 0 && avgArea >= ROOTVSMALL)
        {
            avgArea /= n;
            double xx = 0, xy = 0, xz = 0, yy = 0, yz = 0, zz = 0;
            for (label f : cellFaces[c])
                if (f < nInternal)
                {
                    const Vec3 s = S[f] / avgArea;
                    xx += s.x * s.x;
                    xy += s.x * s.y;
                    xz += s.x * s.z;
                    yy += s.y * s.y;
                    yz += s.y * s.z;
                    zz += s.z * s.z;
                }
            const double d = xx * yy * zz - xx * yz * yz - xy * xy * zz + xy * yz * xz +
                             xz * xy * yz - xz * yy * xz;
            det = std::abs(d) / 8.0;
        }
        if (det < 1e-3) r.cells.push_back(c);
        minDet = std::min(minDet, det);
        sumDet += det;
    }
    if (cellFaces.size() > 0)
    {
        r.minDeterminant = minDet;
        r.averageDeterminant = sumDet / cellFaces.size();
    }
    r.failed = !r.cells.empty();
    return r;
}

} // namespace pd::check
