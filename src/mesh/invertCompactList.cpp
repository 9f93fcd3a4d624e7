#include "mesh/Addressing.hpp"

#include "core/Chunks.hpp"
#include "core/RawVector.hpp"
#include "core/Threads.hpp"

#include <algorithm>
#include <omp.h>

namespace pd
{

labelCompactList invertCompactList(const labelCompactList& list, label nTargets)
{
    return invertCompactList(list, nTargets, 0, list.size());
}

// Count then fill, the rows cut into one chunk per thread: each chunk counts its values per
// target, the counts are summed target-major (chunk 0's rows first in every target), and each
// chunk fills at its own cursors. Every target's rows come out ascending, as from one serial
// pass, on any thread count. One table of counts per chunk (4 bytes a target), not per fixed
// chunk as bucketScatter keeps: its eight would be 74 MB for the 2.2M-tet cube's dual points.
labelCompactList invertCompactList(const labelCompactList& list, label nTargets, label firstRow,
                                   label lastRow)
{
    const label nRows = lastRow - firstRow;
    const label nValues = list.offsets[lastRow] - list.offsets[firstRow];
    const int nChunks = pd::worthThreads(nValues) ? std::max(1, omp_get_max_threads()) : 1;
    auto chunkRow = [&](int k) { return firstRow + pd::chunkBegin(nRows, k, nChunks); };
    // cursor[k * nTargets + v]: chunk k's count of v, then its next position for v.
    RawVector<label> cursor(static_cast<std::size_t>(nChunks) * static_cast<std::size_t>(nTargets));
#pragma omp parallel for schedule(static, 1) if (nChunks > 1)
    for (int k = 0; k < nChunks; ++k)
    {
        label* count = cursor.data() + static_cast<std::size_t>(k) * nTargets;
        std::fill(count, count + nTargets, 0);
        for (label r = chunkRow(k); r < chunkRow(k + 1); ++r)
            for (label v : list[r]) ++count[v];
    }
    labelCompactList out;
    out.offsets.resize(static_cast<std::size_t>(nTargets) + 1);
    label total = 0;
    for (label v = 0; v < nTargets; ++v)
    {
        out.offsets[v] = total;
        for (int k = 0; k < nChunks; ++k)
        {
            label& c = cursor[static_cast<std::size_t>(k) * nTargets + v];
            const label n = c;
            c = total;
            total += n;
        }
    }
    out.offsets[nTargets] = total;
    out.values.resize(static_cast<std::size_t>(total));
#pragma omp parallel for schedule(static, 1) if (nChunks > 1)
    for (int k = 0; k < nChunks; ++k)
    {
        label* at = cursor.data() + static_cast<std::size_t>(k) * nTargets;
        for (label r = chunkRow(k); r < chunkRow(k + 1); ++r)
            for (label v : list[r]) out.values[at[v]++] = r;
    }
    return out;
}

labelCompactList invertCompactListFor(const labelCompactList& list,
                                      const std::vector<label>& rowOfTarget, label nRows)
{
    // As invertCompactList, over the list's rows in a chunk per thread, with counts per row of
    // the result (a few thousand): a scan of every face for a handful of points, in parallel.
    const label nListRows = list.size();
    const int nChunks = pd::worthThreads(static_cast<std::int64_t>(list.values.size()))
                            ? std::max(1, omp_get_max_threads())
                            : 1;
    auto chunkRow = [&](int k) { return pd::chunkBegin(nListRows, k, nChunks); };
    std::vector<label> cursor(static_cast<std::size_t>(nChunks) * static_cast<std::size_t>(nRows),
                              0);
#pragma omp parallel for schedule(static, 1) if (nChunks > 1)
    for (int k = 0; k < nChunks; ++k)
    {
        label* count = cursor.data() + static_cast<std::size_t>(k) * nRows;
        for (label r = chunkRow(k); r < chunkRow(k + 1); ++r)
            for (label v : list[r])
                if (rowOfTarget[v] != NO_INDEX) ++count[rowOfTarget[v]];
    }
    labelCompactList out;
    out.offsets.resize(static_cast<std::size_t>(nRows) + 1);
    label total = 0;
    for (label row = 0; row < nRows; ++row)
    {
        out.offsets[row] = total;
        for (int k = 0; k < nChunks; ++k)
        {
            label& c = cursor[static_cast<std::size_t>(k) * nRows + row];
            const label n = c;
            c = total;
            total += n;
        }
    }
    out.offsets[nRows] = total;
    out.values.resize(static_cast<std::size_t>(total));
#pragma omp parallel for schedule(static, 1) if (nChunks > 1)
    for (int k = 0; k < nChunks; ++k)
    {
        label* at = cursor.data() + static_cast<std::size_t>(k) * nRows;
        for (label r = chunkRow(k); r < chunkRow(k + 1); ++r)
            for (label v : list[r])
                if (rowOfTarget[v] != NO_INDEX) out.values[at[rowOfTarget[v]]++] = r;
    }
    return out;
}

} // namespace pd
