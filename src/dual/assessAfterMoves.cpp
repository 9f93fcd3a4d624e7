// assessAfterMoves: assessCells' figures after the quality stage's moves, from a watch on the
// faces kept before them (FaceWatch) and the faces the moves changed.
#include "dual/DualQuality.hpp"

#include "check/checks.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace pd
{

namespace
{

double cosineOf(double degrees)
{
    return std::cos(degrees * std::numbers::pi / 180.0);
}

} // namespace

FaceWatch::FaceWatch(const QualityLimits& repairLimits, double angleFrom, double skewnessFrom)
    : limits(repairLimits),
      // Never above the limits: a face not watched must be a face that passed them.
      cosineBelow(cosineOf(std::min(angleFrom, repairLimits.maxNonOrthogonality))),
      skewnessAbove(std::min(skewnessFrom, repairLimits.maxSkewness))
{
}

FaceWatch FaceWatch::part() const
{
    FaceWatch part = *this;
    part.cosines.clear();
    part.bounds.clear();
    part.changedFaces.clear();
    part.allPassed = true;
    return part;
}

void FaceWatch::note(label f, bool pyramidsPositive, double cosine, double skewnessBound)
{
    if (!pyramidsPositive) allPassed = false;
    if (cosine < cosineBelow)
    {
        cosines.emplace_back(f, cosine);
        if (cosine < cosineOf(limits.maxNonOrthogonality)) allPassed = false;
    }
    if (skewnessBound > skewnessAbove) bounds.emplace_back(skewnessBound, f);
}

void FaceWatch::noteCell(double volume)
{
    if (!(volume > 0)) allPassed = false;
}

void FaceWatch::merge(const FaceWatch& part)
{
    cosines.insert(cosines.end(), part.cosines.begin(), part.cosines.end());
    bounds.insert(bounds.end(), part.bounds.begin(), part.bounds.end());
    allPassed = allPassed && part.allPassed;
}

namespace
{

// The changed faces (and their cells) assessed as assessCells does, into `q`; their worst into
// minCos and maxSkew.
void assessChangedFaces(const PolyMesh& m, const FaceWatch& watch, CellQuality& q, double& minCos,
                        double& maxSkew)
{
    const CachedGeometry g(m);
    const double cosLimit = cosineOf(watch.limits.maxNonOrthogonality);
    for (label f : watch.changedFaces)
    {
        const FaceFailures fails = assessFace(m, g, f, watch.limits, cosLimit, minCos, maxSkew);
        q.nNegativePyramids += fails.pyramid ? 1 : 0;
        q.nNonOrthogonal += fails.nonOrthogonal ? 1 : 0;
        q.nSkew += fails.skew ? 1 : 0;
        const label cells[2] = {m.owner[f], f < m.nInternalFaces() ? m.neighbour[f] : NO_INDEX};
        for (label c : cells)
            if (c != NO_INDEX && (fails.any() || !(g.cellVolumes[c] > 0))) q.bad[c] = true;
    }
}

} // namespace

std::optional<CellQuality> assessAfterMoves(const PolyMesh& m, const FaceWatch& watch)
{
    if (!watch.allPassed) return std::nullopt;
    Mask changed(m.nFaces(), 0);
    for (label f : watch.changedFaces) changed[f] = 1;
    CellQuality q;
    q.bad.assign(m.nCells(), false);
    double minCos = 1, maxSkew = 0;
    assessChangedFaces(m, watch, q, minCos, maxSkew);
    // The unchanged faces' worst from the watch: their geometry is as it was (a moved point
    // changes every face of its cells).
    for (const auto& [f, cosine] : watch.cosines)
        if (!changed[f]) minCos = std::min(minCos, cosine);
    // Skewness walked out face by face from the highest bound down, as long as a bound can
    // still beat the worst so far (it is never below the figure).
    std::vector<std::pair<double, label>> byBound;
    for (const auto& entry : watch.bounds)
        if (!changed[entry.second]) byBound.push_back(entry);
    std::make_heap(byBound.begin(), byBound.end());
    while (!byBound.empty() && byBound.front().first > maxSkew)
    {
        std::pop_heap(byBound.begin(), byBound.end());
        const double skew = check::faceSkewness(m, byBound.back().second);
        byBound.pop_back();
        // A face that failed before: the mesh did not pass, the figures need the whole count.
        if (skew > watch.limits.maxSkewness) return std::nullopt;
        maxSkew = std::max(maxSkew, skew);
    }
    // Exact only where the worst is above what the watch left out.
    if (!(minCos < watch.cosineBelow) || !(maxSkew > watch.skewnessAbove)) return std::nullopt;
    q.maxSkewness = maxSkew;
    q.maxNonOrthogonality = std::acos(std::clamp(minCos, -1.0, 1.0)) * 180.0 / std::numbers::pi;
    q.nBad = static_cast<label>(std::count(q.bad.begin(), q.bad.end(), true));
    return q;
}

} // namespace pd
