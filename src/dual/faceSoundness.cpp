// faceSoundness: a face's tets from its centre and its flatness, what the quality stage keeps.
#include "dual/DualQuality.hpp"

#include <cmath>

namespace pd
{

FaceSoundness faceSoundness(std::span<const label> face, const std::vector<Vec3>& points,
                            const Vec3& centre, const Vec3& area, const Vec3& towardOwner,
                            const Vec3* towardNeighbour, double flatnessEnough)
{
    FaceSoundness out;
    const std::size_t n = face.size();
    // The cross products are twice the triangles' areas; `area` is the area itself. Their
    // roots wait (squares kept) only where a bound may spare them.
    constexpr std::size_t maxDeferred = 16;
    const bool deferRoots = n <= maxDeferred && flatnessEnough <= 1;
    double square[maxDeferred];
    double sumOfSquares = 0, sumOfAreas = 0;
    for (std::size_t i = 0; i < n; ++i)
    {
        const Vec3& a = points[face[i]];
        const Vec3& b = points[face[(i + 1) % n]];
        const Vec3 triangle = cross(a - centre, b - centre);
        if (!(dot(triangle, towardOwner) > 0)) out.tetsPositive = false;
        if (towardNeighbour && !(dot(triangle, *towardNeighbour) > 0)) out.tetsPositive = false;
        const double s = magSqr(triangle);
        if (deferRoots)
        {
            square[i] = s;
            sumOfSquares += s;
        }
        else
            sumOfAreas += std::sqrt(s);
    }
    if (deferRoots)
    {
        // The sum of n roots is at most the root of n times the sum of their squares: where
        // that bounds the flatness above flatnessEnough (1 % to spare for round-off), no root.
        if (static_cast<double>(n) * sumOfSquares * flatnessEnough * flatnessEnough <=
            0.99 * 4 * magSqr(area))
        {
            out.flatness = 1;
            return out;
        }
        for (std::size_t i = 0; i < n; ++i) sumOfAreas += std::sqrt(square[i]);
    }
    out.flatness = sumOfAreas > 0 ? 2 * mag(area) / sumOfAreas : 0;
    return out;
}

} // namespace pd
