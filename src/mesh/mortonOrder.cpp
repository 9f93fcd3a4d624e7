#include "core/RadixSort.hpp"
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
    struct Keyed
    {
        std::uint64_t key;
        label index;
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
    // Stable, on items in index order: ties by index.
    radixSortBy(keyed, 63, [](const Keyed& k) { return k.key; });
    for (label k = 0; k < n; ++k) order[k] = keyed[k].index;
    return order;
}

} // namespace pd
