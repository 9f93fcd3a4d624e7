#include "core/Threads.hpp"
#include "mesh/Addressing.hpp"

#include <algorithm>

namespace pd
{

labelCompactList buildCellPoints(const labelCompactList& cellFaces, const labelCompactList& faces,
                                 label /*nPoints*/)
{
    // Count, then fill at prefix-summed positions; cells are independent, so both passes run
    // in parallel and the result does not depend on the thread count.
    const label nCells = cellFaces.size();
    labelCompactList result;
    result.offsets.assign(nCells + 1, 0);
    auto collect = [&](label c, std::vector<label>& scratch)
    {
        scratch.clear();
        for (label f : cellFaces[c])
            for (label v : faces[f]) scratch.push_back(v);
        std::sort(scratch.begin(), scratch.end());
        scratch.erase(std::unique(scratch.begin(), scratch.end()), scratch.end());
    };
#pragma omp parallel if (pd::worthThreads(nCells))
    {
        std::vector<label> scratch;
#pragma omp for schedule(static)
        for (label c = 0; c < nCells; ++c)
        {
            collect(c, scratch);
            result.offsets[c + 1] = static_cast<label>(scratch.size());
        }
    }
    for (label c = 0; c < nCells; ++c) result.offsets[c + 1] += result.offsets[c];
    result.values.resize(result.offsets.back());
#pragma omp parallel if (pd::worthThreads(nCells))
    {
        std::vector<label> scratch;
#pragma omp for schedule(static)
        for (label c = 0; c < nCells; ++c)
        {
            collect(c, scratch);
            std::copy(scratch.begin(), scratch.end(), result.values.begin() + result.offsets[c]);
        }
    }
    return result;
}

} // namespace pd
