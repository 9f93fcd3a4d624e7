// assessCells: every cell of a dual against the repair's limits (the figures checkMesh counts).
#include "dual/DualQuality.hpp"

#include "check/checks.hpp"
#include "core/Mask.hpp"
#include "core/Threads.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace pd
{

FaceFailures assessFace(const PolyMesh& m, const CachedGeometry& g, label f,
                        const QualityLimits& limits, double cosLimit, double& minCos,
                        double& maxSkew)
{
    const auto& S = g.faceAreas;
    const auto& xf = g.faceCentres;
    const auto& C = g.cellCentres;
    const auto& V = g.cellVolumes;
    FaceFailures fails;
    const label own = m.owner[f];
    // Pyramids must be positive with a margin relative to the cell, not just above checkMesh's
    // absolute -1e-15 (meaningless for millimetre cells).
    fails.pyramid = !(dot(S[f], xf[f] - C[own]) / 3.0 > 1e-10 * std::abs(V[own]));
    if (f < m.nInternalFaces())
    {
        const label nei = m.neighbour[f];
        if (!(dot(S[f], C[nei] - xf[f]) / 3.0 > 1e-10 * std::abs(V[nei]))) fails.pyramid = true;
        const Vec3 d = C[nei] - C[own];
        // The figure only where it may lower the worst so far or fail the limit.
        if (!check::cosineSurelyAbove(d, S[f], std::max(minCos, cosLimit)))
        {
            const double cosine = check::nonOrthogonalityCosine(d, S[f]);
            minCos = std::min(minCos, cosine);
            fails.nonOrthogonal = cosine < cosLimit;
        }
    }
    // The walk round the face only where its bound is above the worst so far or the limit.
    const double skew = check::faceSkewnessAbove(m, f, std::min(maxSkew, limits.maxSkewness));
    maxSkew = std::max(maxSkew, skew);
    fails.skew = skew > limits.maxSkewness;
    return fails;
}

CellQuality assessCells(const PolyMesh& m, const QualityLimits& limits)
{
    CellQuality q;
    const label nCells = m.nCells();
    const label nFaces = m.nFaces();
    const label nInternal = m.nInternalFaces();
    const CachedGeometry g(m);
    const auto& V = g.cellVolumes;
    q.bad.assign(nCells, false);
    for (label c = 0; c < nCells; ++c)
        if (!(V[c] > 0)) q.bad[c] = true;
    const double cosLimit = std::cos(limits.maxNonOrthogonality * std::numbers::pi / 180.0);
    // Faces in parallel (each writes only its own flag), cells flagged serially afterwards.
    // A face's skewness is walked out only where its bound is above the thread's highest so
    // far or the limit: the others can change neither the maximum nor the failing faces, so
    // the figures are the same on any thread count.
    Mask faceBad(nFaces, 0);
    double minCos = 1, maxSkew = 0;
    label nPyr = 0, nOrtho = 0, nSkew = 0;
#pragma omp parallel for schedule(static) reduction(min : minCos) reduction(max : maxSkew) reduction(+ : nPyr, nOrtho, nSkew) if (pd::worthThreads(nFaces))
    for (label f = 0; f < nFaces; ++f)
    {
        const FaceFailures fails = assessFace(m, g, f, limits, cosLimit, minCos, maxSkew);
        nPyr += fails.pyramid ? 1 : 0;
        nOrtho += fails.nonOrthogonal ? 1 : 0;
        nSkew += fails.skew ? 1 : 0;
        faceBad[f] = fails.any();
    }
    for (label f = 0; f < nFaces; ++f)
        if (faceBad[f])
        {
            q.bad[m.owner[f]] = true;
            if (f < nInternal) q.bad[m.neighbour[f]] = true;
        }
    q.nNegativePyramids = nPyr;
    q.nNonOrthogonal = nOrtho;
    q.nSkew = nSkew;
    q.maxSkewness = maxSkew;
    q.maxNonOrthogonality = std::acos(std::clamp(minCos, -1.0, 1.0)) * 180.0 / std::numbers::pi;
    q.nBad = static_cast<label>(std::count(q.bad.begin(), q.bad.end(), true));
    return q;
}

} // namespace pd
