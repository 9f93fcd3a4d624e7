#include "mesh/Addressing.hpp"

#include <algorithm>

namespace pd
{

labelCompactList buildPointCells(const labelCompactList& cellFaces, const labelCompactList& faces,
                                 label nPoints)
{
    // Count-then-fill over the cells in ascending order: a point meets a cell through several
    // faces, and `last[p]` (the last cell counted at p) drops the repeats, so rows come out
    // ascending and unique with no per-point sort.
    const label nCells = cellFaces.size();
    CompactListBuilder<label> builder(nPoints);
    std::vector<label> last(nPoints, NO_INDEX);
    for (label c = 0; c < nCells; ++c)
        for (label f : cellFaces[c])
            for (label v : faces[f])
                if (last[v] != c)
                {
                    last[v] = c;
                    builder.count(v);
                }
    builder.startFill();
    std::fill(last.begin(), last.end(), NO_INDEX);
    for (label c = 0; c < nCells; ++c)
        for (label f : cellFaces[c])
            for (label v : faces[f])
                if (last[v] != c)
                {
                    last[v] = c;
                    builder.fill(v, c);
                }
    return builder.finish();
}

} // namespace pd
