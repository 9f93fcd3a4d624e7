#include "check/checks.hpp"

#include <numeric>

namespace pd::check
{

RegionsReport countRegions(const PolyMesh& mesh)
{
    // Union-find over internal faces, then regions numbered in order of their lowest cell.
    const label nCells = mesh.nCells();
    std::vector<label> parent(nCells);
    std::iota(parent.begin(), parent.end(), 0);
    auto find = [&](label c)
    {
        while (parent[c] != c)
        {
            parent[c] = parent[parent[c]];
            c = parent[c];
        }
        return c;
    };
    for (label f = 0; f < mesh.nInternalFaces(); ++f)
    {
        const label a = find(mesh.owner[f]), b = find(mesh.neighbour[f]);
        if (a != b) parent[std::max(a, b)] = std::min(a, b);
    }
    RegionsReport r;
    r.cellRegion.assign(nCells, NO_INDEX);
    std::vector<label> regionOfRoot(nCells, NO_INDEX);
    for (label c = 0; c < nCells; ++c)
    {
        const label root = find(c);
        if (regionOfRoot[root] == NO_INDEX) regionOfRoot[root] = r.nRegions++;
        r.cellRegion[c] = regionOfRoot[root];
    }
    return r;
}

} // namespace pd::check
