#include "geometry/Polygon.hpp"

#include "core/Tolerances.hpp"

namespace pd
{

Vec3 newellNormal(std::span<const label> loop, const std::vector<Vec3>& points)
{
    Vec3 n;
    const std::size_t k = loop.size();
    for (std::size_t i = 0; i < k; ++i)
    {
        const Vec3& a = points[loop[i]];
        const Vec3& b = points[loop[(i + 1) % k]];
        n.x += (a.y - b.y) * (a.z + b.z);
        n.y += (a.z - b.z) * (a.x + b.x);
        n.z += (a.x - b.x) * (a.y + b.y);
    }
    return n;
}

Vec3 vertexAverage(std::span<const label> loop, const std::vector<Vec3>& points)
{
    Vec3 c;
    for (label v : loop) c += points[v];
    return c / static_cast<double>(loop.size());
}

void faceCentreAndArea(std::span<const label> loop, const std::vector<Vec3>& points, Vec3& centre,
                       Vec3& areaVector)
{
    const std::size_t k = loop.size();
    if (k == 3)
    {
        const Vec3& a = points[loop[0]];
        const Vec3& b = points[loop[1]];
        const Vec3& c = points[loop[2]];
        centre = (a + b + c) / 3.0;
        areaVector = 0.5 * cross(b - a, c - a);
        return;
    }
    const Vec3 average = vertexAverage(loop, points);
    Vec3 sumN;
    double sumA = 0;
    Vec3 sumAc;
    for (std::size_t i = 0; i < k; ++i)
    {
        const Vec3& p = points[loop[i]];
        const Vec3& q = points[loop[(i + 1) % k]];
        const Vec3 c = p + q + average;
        const Vec3 n = cross(q - p, average - p);
        const double a = mag(n);
        sumN += n;
        sumA += a;
        sumAc += a * c;
    }
    // OpenFOAM's guard for degenerate faces.
    if (sumA < ROOTVSMALL)
    {
        centre = average;
        areaVector = Vec3{};
        return;
    }
    centre = sumAc / (3.0 * sumA);
    areaVector = 0.5 * sumN;
}

std::pair<label, label> neighboursInLoop(std::span<const label> loop, label p)
{
    const std::size_t n = loop.size();
    for (std::size_t i = 0; i < n; ++i)
        if (loop[i] == p) return {loop[(i + n - 1) % n], loop[(i + 1) % n]};
    return {NO_INDEX, NO_INDEX};
}

} // namespace pd
