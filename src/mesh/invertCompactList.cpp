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

labelCompactList invertCompactListFor(const labelCompactList& list,
                                      const std::vector<label>& rowOfTarget, label nRows)
{
    CompactListBuilder<label> builder(nRows);
    for (label r = 0; r < list.size(); ++r)
        for (label v : list[r])
            if (rowOfTarget[v] != NO_INDEX) builder.count(rowOfTarget[v]);
    builder.startFill();
    for (label r = 0; r < list.size(); ++r)
        for (label v : list[r])
            if (rowOfTarget[v] != NO_INDEX) builder.fill(rowOfTarget[v], r);
    return builder.finish();
}

} // namespace pd
