#pragma once
// radixSortBy: a stable least-significant-digit radix sort by an unsigned integer key.
//   items (n)   sorted in place by key(item), equal keys left in their input order
//   keyBits     the keys are below 2^keyBits (std::bit_width of the key range)
// Serial, 11 bits a pass (a pass is skipped where every item has the same digit): several
// times std::sort's speed on the tens of thousands of items it serves (a mesh's points along
// a curve, its boundary's face sides by edge), with the same result as a sort by (key, input
// position).
#include <algorithm>
#include <cstdint>
#include <vector>

namespace pd
{

template <class T, class Key> void radixSortBy(std::vector<T>& items, int keyBits, Key&& key)
{
    if (items.size() < 2) return;
    constexpr int digitBits = 11;
    constexpr std::size_t nDigits = std::size_t{1} << digitBits;
    std::vector<T> buffer(items.size());
    std::vector<std::size_t> start(nDigits + 1);
    for (int shift = 0; shift < keyBits; shift += digitBits)
    {
        auto digit = [&](const T& item)
        {
            return static_cast<std::size_t>(static_cast<std::uint64_t>(key(item)) >> shift) &
                   (nDigits - 1);
        };
        std::fill(start.begin(), start.end(), 0);
        for (const T& item : items) ++start[digit(item) + 1];
        if (start[digit(items.front()) + 1] == items.size()) continue;
        for (std::size_t d = 0; d < nDigits; ++d) start[d + 1] += start[d];
        for (const T& item : items) buffer[start[digit(item)]++] = item;
        items.swap(buffer);
    }
}

} // namespace pd
