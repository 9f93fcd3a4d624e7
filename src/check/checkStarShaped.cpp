#include "check/checks.hpp"

#include <algorithm>

namespace pd::check
{

StarShapedReport checkStarShaped(const PolyMesh& mesh)
{
    // Every face is split into triangles (x_f, p_i, p_i+1) and each closed by the cell centre;
    // the cell is star-shaped about its centre with respect to this decomposition only when all
    // these tets have positive volume on the side of the cell (thesis 4.2: G. Balafas, Polyhedral
    // Mesh Generation for CFD-Analysis of Complex Structures, 2014).
    const auto& xf = mesh.faceCentres();
    const auto& C = mesh.cellCentres();
    const auto& V = mesh.cellVolumes();
    const label nCells = mesh.nCells();
    std::vector<double> minTet(nCells, 1e300);
    std::vector<label> nTets(nCells, 0);
    for (label f = 0; f < mesh.nFaces(); ++f)
    {
        const auto face = mesh.faces[f];
        const std::size_t n = face.size();
        const bool internal = f < mesh.nInternalFaces();
        for (std::size_t i = 0; i < n; ++i)
        {
            const Vec3& a = mesh.points[face[i]];
            const Vec3& b = mesh.points[face[(i + 1) % n]];
            const Vec3 area =
                cross(a - xf[f], b - xf[f]); // 2 x triangle area vector, outward from the owner
            const label own = mesh.owner[f];
            minTet[own] = std::min(minTet[own], dot(area, xf[f] - C[own]) / 6.0);
            ++nTets[own];
            if (internal)
            {
                const label nei = mesh.neighbour[f];
                minTet[nei] = std::min(minTet[nei], dot(area, C[nei] - xf[f]) / 6.0);
                ++nTets[nei];
            }
        }
    }
    StarShapedReport r;
    r.minTetVolumeRatio = nCells ? 1e300 : 0;
    for (label c = 0; c < nCells; ++c)
    {
        // Relative to the mean tet volume, so the figure is scale-free.
        const double mean = nTets[c] ? std::abs(V[c]) / nTets[c] : 0;
        const double ratio = mean > VSMALL ? minTet[c] / mean : (minTet[c] > 0 ? 1 : -1);
        r.minTetVolumeRatio = std::min(r.minTetVolumeRatio, ratio);
        if (!(minTet[c] > 0)) r.cells.push_back(c);
    }
    r.failed = !r.cells.empty();
    return r;
}

} // namespace pd::check
