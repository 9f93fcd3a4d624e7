#include "core/Threads.hpp"
#include "mesh/SpatialOrder.hpp"

#include <algorithm>
#include <cstdint>

namespace pd
{

namespace
{

// The 21 low bits of x spread to every third bit of a 63-bit word.
std::uint64_t spreadBits(std::uint64_t x)
{
    x &= 0x1fffff;
    x = (x | x << 32) & 0x1f00000000ffffULL;
    x = (x | x << 16) & 0x1f0000ff0000ffULL;
    x = (x | x << 8) & 0x100f00f00f00f00fULL;
    x = (x | x << 4) & 0x10c30c30c30c30c3ULL;
    x = (x | x << 2) & 0x1249249249249249ULL;
    return x;
}

struct Keyed
{
    std::uint64_t key;
    label index;
};

// By key, ties by index: a radix sort (11 bits a pass over the 63-bit keys, passes where every
// key has the same digit skipped) is stable, and the items come in index order. Serial, and
// 6x std::sort's speed (3.2 -> 0.5 ms for the 300k-tet cube's 52k points).
void sortByKey(std::vector<Keyed>& items)
{
    if (items.empty()) return;
    constexpr int digitBits = 11;
    constexpr std::size_t nDigits = std::size_t{1} << digitBits;
    std::vector<Keyed> buffer(items.size());
    std::vector<std::size_t> start(nDigits + 1);
    for (int shift = 0; shift < 63; shift += digitBits)
    {
        auto digit = [shift](const Keyed& k) { return (k.key >> shift) & (nDigits - 1); };
        std::fill(start.begin(), start.end(), 0);
        for (const Keyed& k : items) ++start[digit(k) + 1];
        if (start[digit(items.front()) + 1] == items.size()) continue;
        for (std::size_t d = 0; d < nDigits; ++d) start[d + 1] += start[d];
        for (const Keyed& k : items) buffer[start[digit(k)]++] = k;
        items.swap(buffer);
    }
}

} // namespace

std::vector<label> mortonOrder(std::span<const Vec3> points)
{
    const label n = static_cast<label>(points.size());
    std::vector<label> order(n);
    if (n == 0) return order;
    Vec3 lo = points[0], hi = points[0];
    for (const Vec3& p : points)
    {
        lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
        hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
    }
    // One scale for all axes keeps the curve's cells cubic in a long thin domain.
    const double extent = std::max({hi.x - lo.x, hi.y - lo.y, hi.z - lo.z});
    const double scale = extent > 0 ? 2097151.0 / extent : 0.0;
    auto cellOf = [&](double x, double low)
    {
        const double q = (x - low) * scale;
        return q > 0 ? static_cast<std::uint64_t>(std::min(q, 2097151.0))
                     : std::uint64_t{0}; // NaN to 0
    };
    std::vector<Keyed> keyed(n);
#pragma omp parallel for schedule(static) if (pd::worthThreads(n))
    for (label i = 0; i < n; ++i)
    {
        const Vec3& p = points[i];
        keyed[i] = {spreadBits(cellOf(p.x, lo.x)) | spreadBits(cellOf(p.y, lo.y)) << 1 |
                        spreadBits(cellOf(p.z, lo.z)) << 2,
                    i};
    }
    sortByKey(keyed);
    for (label k = 0; k < n; ++k) order[k] = keyed[k].index;
    return order;
}

} // namespace pd
