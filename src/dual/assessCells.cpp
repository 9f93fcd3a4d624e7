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

CellQuality assessCells(const PolyMesh& m, const QualityLimits& limits)
{
    CellQuality q;
    const label nCells = m.nCells();
    const label nFaces = m.nFaces();
    const label nInternal = m.nInternalFaces();
    const auto& S = m.faceAreas();
    const auto& xf = m.faceCentres();
    const auto& C = m.cellCentres();
    const auto& V = m.cellVolumes();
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
        const label own = m.owner[f];
        // Pyramids must be positive with a margin relative to the cell, not just above
        // checkMesh's absolute -1e-15 (meaningless for millimetre cells).
        const double pyrOwn = dot(S[f], xf[f] - C[own]) / 3.0;
        bool bad = !(pyrOwn > 1e-10 * std::abs(V[own]));
        double skew;
        if (f < nInternal)
        {
            const label nei = m.neighbour[f];
            const double pyrNei = dot(S[f], C[nei] - xf[f]) / 3.0;
            if (!(pyrNei > 1e-10 * std::abs(V[nei]))) bad = true;
            nPyr += bad ? 1 : 0;
            const Vec3 d = C[nei] - C[own];
            // The figure only where it may lower the thread's worst or fail the limit.
            if (!check::cosineSurelyAbove(d, S[f], std::max(minCos, cosLimit)))
            {
                const double cosine = check::nonOrthogonalityCosine(d, S[f]);
                minCos = std::min(minCos, cosine);
                if (cosine < cosLimit)
                {
                    bad = true;
                    ++nOrtho;
                }
            }
            skew = check::faceSkewnessAbove(m, f, std::min(maxSkew, limits.maxSkewness));
        }
        else
        {
            nPyr += bad ? 1 : 0;
            skew = check::faceSkewnessAbove(m, f, std::min(maxSkew, limits.maxSkewness));
        }
        maxSkew = std::max(maxSkew, skew);
        if (skew > limits.maxSkewness)
        {
            bad = true;
            ++nSkew;
        }
        faceBad[f] = bad;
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
