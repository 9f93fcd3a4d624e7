// cellInverseLengths, CellShrinkGuard: the quality stage's bound on how much it shortens a cell
// (DualQuality.hpp).
#include "dual/DualQuality.hpp"

#include "core/Assert.hpp"

#include <cmath>

namespace pd
{

namespace
{

// One of each opposite pair of the 26 directions from a cube's centre to its faces', edges'
// and corners' midpoints, unit.
std::array<Vec3, cellLengthDirections> lengthDirections()
{
    std::array<Vec3, cellLengthDirections> directions{};
    std::size_t k = 0;
    for (int x = -1; x <= 1; ++x)
        for (int y = -1; y <= 1; ++y)
            for (int z = -1; z <= 1; ++z)
                if (x > 0 || (x == 0 && y > 0) || (x == 0 && y == 0 && z > 0))
                    directions[k++] = normalised(Vec3{
                        static_cast<double>(x), static_cast<double>(y), static_cast<double>(z)});
    return directions;
}

} // namespace

CellInverseLengths cellInverseLengths(std::span<const label> cellFaces,
                                      const std::vector<Vec3>& faceAreas, double volume)
{
    static const std::array<Vec3, cellLengthDirections> directions = lengthDirections();
    CellInverseLengths inverse{};
    for (label f : cellFaces)
    {
        const Vec3& S = faceAreas[f];
        for (int k = 0; k < cellLengthDirections; ++k)
            inverse[k] += std::abs(dot(directions[k], S));
    }
    for (double& x : inverse) x *= 0.5 / volume;
    return inverse;
}

CellShrinkGuard::CellShrinkGuard(label nCells, double shrink)
    : maxGrowth_(1 / (1 - shrink)), rowOfCell_(nCells, NO_INDEX)
{
    PD_ASSERT(shrink >= 0 && shrink < 1);
}

void CellShrinkGuard::record(label c, const CellInverseLengths& before)
{
    PD_DEBUG_ASSERT(!knows(c));
    rowOfCell_[c] = static_cast<label>(before_.size());
    before_.push_back(before);
}

bool CellShrinkGuard::allows(label c, const CellInverseLengths& now) const
{
    PD_DEBUG_ASSERT(knows(c));
    const CellInverseLengths& before = before_[rowOfCell_[c]];
    for (int k = 0; k < cellLengthDirections; ++k)
        if (!(now[k] <= before[k] * maxGrowth_)) return false;
    return true;
}

} // namespace pd
