#include "mesh/Addressing.hpp"

namespace pd
{

labelCompactList buildCellFaces(const std::vector<label>& owner,
                                const std::vector<label>& neighbour, label nCells)
{
    CompactListBuilder<label> builder(nCells);
    const label nFaces = static_cast<label>(owner.size());
    const label nInternal = static_cast<label>(neighbour.size());
    for (label f = 0; f < nFaces; ++f)
    {
        builder.count(owner[f]);
        if (f < nInternal) builder.count(neighbour[f]);
    }
    builder.startFill();
    for (label f = 0; f < nFaces; ++f)
    {
        builder.fill(owner[f], f);
        if (f < nInternal) builder.fill(neighbour[f], f);
    }
    return builder.finish();
}

} // namespace pd
