#include "mesh/Addressing.hpp"

#include "core/Chunks.hpp"
#include "core/RawVector.hpp"
#include "core/Threads.hpp"

#include <algorithm>
#include <omp.h>

namespace pd
{

namespace
{

// For the rows [firstRow, lastRow) of `list`: result row rowOf(v) (NO_INDEX: none) holds the
// rows containing v, ascending. Count then fill, the rows cut into one chunk per thread: each
// chunk counts its values per result row, the counts are summed row-major (chunk 0's first in
// every row), and each chunk fills at its own cursors, so every row comes out as from one
// serial pass, on any thread count. One table of counts per chunk (4 bytes a result row), not
// per fixed chunk as bucketScatter keeps: its eight would be 74 MB for the 2.2M-tet cube's dual
// points.
template <class RowOf>
labelCompactList invertRows(const labelCompactList& list, label firstRow, label lastRow,
                            label nResultRows, RowOf&& rowOf)
{
    const label nRows = lastRow - firstRow;
    const std::int64_t nValues = list.offsets[lastRow] - list.offsets[firstRow];
    const int nChunks = pd::worthThreads(nValues) ? std::max(1, omp_get_max_threads()) : 1;
    auto chunkRow = [&](int k) { return firstRow + pd::chunkBegin(nRows, k, nChunks); };
    // cursor[k * nResultRows + r]: chunk k's count in result row r, then its next position.
    const auto tableSize =
        static_cast<std::size_t>(nChunks) * static_cast<std::size_t>(nResultRows);
    RawVector<label> cursor(tableSize);
#pragma omp parallel for schedule(static, 1) if (nChunks > 1)
    for (int k = 0; k < nChunks; ++k)
    {
        label* count = cursor.data() + static_cast<std::size_t>(k) * nResultRows;
        std::fill(count, count + nResultRows, 0);
        for (label r = chunkRow(k); r < chunkRow(k + 1); ++r)
            for (label v : list[r])
                if (const label row = rowOf(v); row != NO_INDEX) ++count[row];
    }
    labelCompactList out;
    out.offsets.resize(static_cast<std::size_t>(nResultRows) + 1);
    label total = 0;
    for (label row = 0; row < nResultRows; ++row)
    {
        out.offsets[row] = total;
        for (int k = 0; k < nChunks; ++k)
        {
            label& c = cursor[static_cast<std::size_t>(k) * nResultRows + row];
            const label n = c;
            c = total;
            total += n;
        }
    }
    out.offsets[nResultRows] = total;
    out.values.resize(static_cast<std::size_t>(total));
#pragma omp parallel for schedule(static, 1) if (nChunks > 1)
    for (int k = 0; k < nChunks; ++k)
    {
        label* at = cursor.data() + static_cast<std::size_t>(k) * nResultRows;
        for (label r = chunkRow(k); r < chunkRow(k + 1); ++r)
            for (label v : list[r])
                if (const label row = rowOf(v); row != NO_INDEX) out.values[at[row]++] = r;
    }
    return out;
}

} // namespace

labelCompactList invertCompactList(const labelCompactList& list, label nTargets)
{
    return invertCompactList(list, nTargets, 0, list.size());
}

labelCompactList invertCompactList(const labelCompactList& list, label nTargets, label firstRow,
                                   label lastRow)
{
    return invertRows(list, firstRow, lastRow, nTargets, [](label v) { return v; });
}

labelCompactList invertCompactListFor(const labelCompactList& list,
                                      const std::vector<label>& rowOfTarget, label nRows)
{
    // A scan of every face for a few thousand points: in parallel as well.
    return invertRows(list, 0, list.size(), nRows, [&](label v) { return rowOfTarget[v]; });
}

} // namespace pd
