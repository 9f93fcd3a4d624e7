#pragma once
// bucketScatter: a parallel counting sort of generated items into buckets, without atomics.
//   produce(source, emit)   calls emit(bucket, item) for the items of one source (a face, a cell)
//   bucketStart (nBuckets+1) first item of each bucket
//   items       (bucketStart[nBuckets]) the items, bucket by bucket (or bucketScatterTo's storage)
// Sources are cut into a fixed number of chunks; each chunk counts its items per bucket, the
// counts are prefix-summed bucket-major, and each chunk then writes its items at its own
// cursors. Within a bucket, items come in source order whatever the thread count. Atomic
// cursors would make every write a locked instruction, which stops the processor from
// overlapping the cache misses of these random writes (bench/MEASUREMENTS.md). `produce` runs
// twice (count, then fill) and must emit the same items both times.
#include "core/Chunks.hpp"
#include "core/Label.hpp"
#include "core/RawVector.hpp"
#include "core/Threads.hpp"

#include <vector>

namespace pd
{

// Enough chunks for a few cores' load balance; its count-table costs 4 bytes per bucket each.
constexpr int bucketScatterChunks = 8;

// The same, with the storage the caller's: allocate(total) sizes it, store(position, item)
// writes one item (to several arrays side by side, say).
template <class Item, class Produce, class Allocate, class Store>
void bucketScatterTo(label nBuckets, label nSources, Produce&& produce,
                     std::vector<label>& bucketStart, Allocate&& allocate, Store&& store)
{
    constexpr int nChunks = bucketScatterChunks;
    auto chunkBegin = [&](int k) { return pd::chunkBegin(nSources, k, nChunks); };
    // cursor[k * nBuckets + b]: chunk k's count in bucket b, then its first position there.
    RawVector<label> cursor(static_cast<std::size_t>(nChunks) * static_cast<std::size_t>(nBuckets));
#pragma omp parallel for schedule(static, 1) if (pd::worthThreads(nSources))
    for (int k = 0; k < nChunks; ++k)
    {
        label* count = cursor.data() + static_cast<std::size_t>(k) * nBuckets;
        std::fill(count, count + nBuckets, 0);
        for (label s = chunkBegin(k); s < chunkBegin(k + 1); ++s)
            produce(s, [&](label bucket, const Item&) { ++count[bucket]; });
    }
    bucketStart.assign(nBuckets + 1, 0);
    label total = 0;
    for (label b = 0; b < nBuckets; ++b)
    {
        bucketStart[b] = total;
        for (int k = 0; k < nChunks; ++k)
        {
            label& c = cursor[static_cast<std::size_t>(k) * nBuckets + b];
            const label n = c;
            c = total;
            total += n;
        }
    }
    bucketStart[nBuckets] = total;
    allocate(static_cast<std::size_t>(total));
#pragma omp parallel for schedule(static, 1) if (pd::worthThreads(nSources))
    for (int k = 0; k < nChunks; ++k)
    {
        label* at = cursor.data() + static_cast<std::size_t>(k) * nBuckets;
        for (label s = chunkBegin(k); s < chunkBegin(k + 1); ++s)
            produce(s, [&](label bucket, const Item& item)
                    { store(static_cast<std::size_t>(at[bucket]++), item); });
    }
}

template <class Item, class Produce>
void bucketScatter(label nBuckets, label nSources, Produce&& produce,
                   std::vector<label>& bucketStart, RawVector<Item>& items)
{
    bucketScatterTo<Item>(
        nBuckets, nSources, produce, bucketStart, [&](std::size_t total) { items.resize(total); },
        [&](std::size_t at, const Item& item) { items[at] = item; });
}

} // namespace pd
