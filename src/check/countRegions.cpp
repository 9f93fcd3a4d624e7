#include "check/checks.hpp"
#include "core/UnionFind.hpp"

namespace pd::check
{

RegionsReport countRegions(const PolyMesh& mesh)
{
    // Union-find over internal faces, then regions numbered in order of their lowest cell (so
    // the numbers do not depend on which cell is a set's representative).
    const label nCells = mesh.nCells();
    UnionFind sets(static_cast<std::size_t>(nCells));
    for (label f = 0; f < mesh.nInternalFaces(); ++f) sets.unite(mesh.owner[f], mesh.neighbour[f]);
    RegionsReport r;
    r.cellRegion.assign(nCells, NO_INDEX);
    std::vector<label> regionOfRoot(nCells, NO_INDEX);
    for (label c = 0; c < nCells; ++c)
    {
        const label root = sets.find(c);
        if (regionOfRoot[root] == NO_INDEX) regionOfRoot[root] = r.nRegions++;
        r.cellRegion[c] = regionOfRoot[root];
    }
    return r;
}

} // namespace pd::check
