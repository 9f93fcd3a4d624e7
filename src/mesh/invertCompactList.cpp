#include "mesh/Addressing.hpp"

namespace pd
{

labelCompactList invertCompactList(const labelCompactList& list, label nTargets)
{
    return invertCompactList(list, nTargets, 0, list.size());
}

labelCompactList invertCompactList(const labelCompactList& list, label nTargets, label firstRow,
                                   label lastRow)
{
    CompactListBuilder<label> builder(nTargets);
    for (label r = firstRow; r < lastRow; ++r)
        for (label v : list[r]) builder.count(v);
    builder.startFill();
    for (label r = firstRow; r < lastRow; ++r)
        for (label v : list[r]) builder.fill(v, r);
    return builder.finish();
}

} // namespace pd
