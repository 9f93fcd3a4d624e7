// singleLayerAxis: whether every point lies on one of a slab's two planes (singleLayerAxis.hpp).
#include "mesh/singleLayerAxis.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace pd
{

std::optional<int> singleLayerAxis(const std::vector<Vec3>& points)
{
    if (points.empty()) return std::nullopt;
    Vec3 low = points.front(), high = points.front();
    for (const Vec3& p : points)
        for (int k = 0; k < 3; ++k)
        {
            low[k] = std::min(low[k], p[k]);
            high[k] = std::max(high[k], p[k]);
        }
    std::array<int, 3> axes{0, 1, 2};
    std::sort(axes.begin(), axes.end(),
              [&](int a, int b) { return high[a] - low[a] < high[b] - low[b]; });
    const int thin = axes[0];
    const double thickness = high[thin] - low[thin];
    if (!(thickness > 0) || thickness > 0.25 * (high[axes[1]] - low[axes[1]])) return std::nullopt;
    // Gmsh writes an extruded layer's coordinates as it computes them: the planes to round-off.
    const double tolerance = 1e-9 * thickness;
    const bool onThePlanes = std::all_of(points.begin(), points.end(),
                                         [&](const Vec3& p) {
                                             return p[thin] - low[thin] <= tolerance ||
                                                    high[thin] - p[thin] <= tolerance;
                                         });
    if (!onThePlanes) return std::nullopt;
    return thin;
}

} // namespace pd
