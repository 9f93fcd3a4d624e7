#include "check/checks.hpp"

#include <algorithm>
#include <numeric>

namespace pd::check
{

UpperTriangularReport checkUpperTriangular(const PolyMesh& mesh)
{
    // primitiveMesh::checkUpperTriangular: per cell, its higher neighbours sorted (stably) must
    // come with ascending face labels. The cell face order decides which of two swapped faces
    // is reported, hence OpenFOAM's order.
    UpperTriangularReport r;
    const label nInternal = mesh.nInternalFaces();
    const auto& own = mesh.owner;
    const auto& nei = mesh.neighbour;
    std::vector<label> bad;
    for (label f = 0; f < nInternal; ++f)
        if (own[f] >= nei[f])
        {
            r.failed = true;
            bad.push_back(f);
        }

    const labelCompactList cells = openFoamCellFaces(mesh);
    std::vector<label> nbr, order;
    for (label c = 0; c < cells.size(); ++c)
    {
        const auto faces = cells[c];
        if (faces.empty()) continue;
        nbr.assign(faces.size(), labelMax);
        for (std::size_t i = 0; i < faces.size(); ++i)
        {
            const label f = faces[i];
            if (f >= nInternal) continue;
            const label other = nei[f] == c ? own[f] : nei[f];
            if (c < other) nbr[i] = other;
        }
        order.resize(faces.size());
        std::iota(order.begin(), order.end(), 0);
        std::stable_sort(order.begin(), order.end(),
                         [&](label a, label b) { return nbr[a] < nbr[b]; });

        label prevCell = nbr[order[0]];
        label prevFace = faces[order[0]];
        bool multiple = false;
        for (std::size_t i = 1; i < faces.size(); ++i)
        {
            const label thisCell = nbr[order[i]];
            const label thisFace = faces[order[i]];
            if (thisCell == labelMax) break;
            if (thisCell == prevCell)
            {
                multiple = true;
                bad.push_back(prevFace);
                bad.push_back(thisFace);
            }
            else if (thisFace < prevFace)
            {
                r.failed = true;
                bad.push_back(thisFace);
            }
            prevCell = thisCell;
            prevFace = thisFace;
        }
        r.nCellsWithMultipleFaces += multiple;
    }
    std::sort(bad.begin(), bad.end());
    bad.erase(std::unique(bad.begin(), bad.end()), bad.end());
    r.faces = std::move(bad);
    return r;
}

} // namespace pd::check
