// orthogonalisePoints: the quality stage's orthogonalisation, every point that may move at
// once (a Jacobi step), then the moves round each face they made worse taken back.
#include "dual/DualQuality.hpp"

#include "check/checks.hpp"
#include "core/Assert.hpp"
#include "core/Mask.hpp"
#include "core/Profile.hpp"
#include "core/Threads.hpp"
#include "geometry/Polygon.hpp"
#include "mesh/meshGeometry.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <numeric>

namespace pd
{

namespace
{

// A face may lose flatness down to this (checkMesh's warped faces), or its own where lower.
constexpr double flatnessFloor = 0.8;
// A corner whose turn's sine is above this is convex (then only its sign is watched).
constexpr double convexTurn = 1e-6;
// A face may get worse up to this fraction of the stage's limits (30 deg and a skewness of 1.7
// at the default target of 60 deg): below it the moves trade a little on one face for a lot on
// its neighbours; above it a face is held near where it was.
constexpr double worseningFloor = 0.5;
// Above the floor a face may get worse by this many degrees in a step, up to the worst of the
// mesh before it: held at its own angle exactly, the faces between 30 and 60 deg of a coarse
// mesh held their neighbours' moves back (the cylinder's 25k-cell dual: 18.7 -> 16.9 deg, with
// 3 deg of leeway 14.0, where the mesh's worst did not rise).
constexpr double stepToleranceDegrees = 3;
// ... and not past 10 deg below the limit, where the target stage's search takes over (its
// margin): with the mesh's worst before as the only bound, fragments_5_s0's faces rose toward
// its 69.9 deg and the target stage then left its worst at 59.8 where it reaches 58.9 alone.
constexpr double capBelowLimitDegrees = 10;
// A move shorter than this fraction of the point's shortest edge is round-off, not a move.
constexpr double negligibleMove = 1e-9;
// A move is capped at this fraction of the point's shortest edge: the step's planes are those
// of the faces as they are, and a long move turns them.
constexpr double moveCap = 0.3;
// The pull toward the point itself where its planes leave a direction free, relative to their
// mean weight (three planes at right angles weigh 1 each way).
constexpr double pull = 1e-3;
// A move round a face it made worse is halved this many times before it is taken back.
constexpr std::uint8_t maxHalvings = 3;

// What a move must not make worse, per face: the lowest cosine of its non-orthogonality
// allowed (1 on the boundary), its skewness before (or the floor, where it is below), pyramids
// and face tets (positive toward both centres) and flatness. Floats, rounded the way that
// allows the figure itself (so a face that did not change is never worse), to keep the record
// of the 2.2M-tet cube's 2.6M faces at 42 MB.
struct FaceFigures
{
    float allowedCosine = 1;
    float skewness = 0;
    float flatness = 1;
    bool pyramidsPositive = true;
    bool tetsPositive = true;
};

float roundedDown(double x)
{
    const float f = static_cast<float>(x);
    return static_cast<double>(f) > x ? std::nextafter(f, -std::numeric_limits<float>::infinity())
                                      : f;
}

float roundedUp(double x)
{
    const float f = static_cast<float>(x);
    return static_cast<double>(f) < x ? std::nextafter(f, std::numeric_limits<float>::infinity())
                                      : f;
}

// A face corner's edges: into it and out of it, along the face's loop.
struct CornerEdges
{
    Vec3 in, out;
};

// The sine of a face corner's turn about the face's normal (negative: concave).
double cornerTurn(const CornerEdges& e, const Vec3& area)
{
    return dot(cross(e.in, e.out), area) / (mag(e.in) * mag(e.out) * mag(area) + ROOTVSMALL);
}

class OrthogonalisingStep
{
  public:
    OrthogonalisingStep(PolyMesh& mesh, PolyMesh::Geometry& g, const PointFreedoms& freedom,
                        const QualityLimits& limits)
        : mesh_(mesh), g_(g), freedom_(freedom), pointFaces_(mesh.pointFaces()),
          cellFaces_(mesh.cellFaces()),
          cosineFloor_(
              std::cos(worseningFloor * limits.maxNonOrthogonality * std::numbers::pi / 180)),
          cosineCap_(std::cos(std::max(worseningFloor * limits.maxNonOrthogonality,
                                       limits.maxNonOrthogonality - capBelowLimitDegrees) *
                              std::numbers::pi / 180)),
          skewnessFloor_(worseningFloor * limits.maxSkewness)
    {
    }

    // One step: every point toward its target, then back where its faces got worse. The
    // points that moved and stayed moved.
    label step(Mask& moved)
    {
        {
            PD_PROFILE("record");
            recordFigures();
        }
        const std::vector<Vec3> start = mesh_.points;
        Mask movedNow(mesh_.nPoints(), 0);
        {
            PD_PROFILE("targets");
            moveToTargets(start, movedNow);
        }
        computeFaceGeometry(mesh_.faces, mesh_.points, g_.faceCentres, g_.faceAreas);
        computeCellGeometry(mesh_.owner, cellFaces_, g_.faceCentres, g_.faceAreas, g_.cellCentres,
                            g_.cellVolumes);
        PD_PROFILE("take back");
        std::vector<label> toTest(mesh_.nFaces());
        std::iota(toTest.begin(), toTest.end(), 0);
        while (!toTest.empty()) toTest = takeBackAround(worseFaces(toTest), start, movedNow);
        label count = 0;
        for (label p = 0; p < mesh_.nPoints(); ++p)
            if (movedNow[p]) moved[p] = 1, ++count;
        return count;
    }

  private:
    void recordFigures()
    {
        const label nFaces = mesh_.nFaces();
        before_.resize(nFaces);
        turnsBefore_.resize(mesh_.faces.values.size());
        std::vector<double> cosines(static_cast<std::size_t>(nFaces));
        double worstCosine = 1;
#pragma omp parallel for schedule(static) reduction(min : worstCosine) if (pd::worthThreads(nFaces))
        for (label f = 0; f < nFaces; ++f)
        {
            const Now now = figuresOf(f, skewnessFloor_);
            cosines[f] = now.cosine;
            worstCosine = std::min(worstCosine, now.cosine);
            before_[f] = {0, roundedUp(now.skewness), roundedDown(now.flatness),
                          now.pyramidsPositive, now.tetsPositive};
            const auto face = mesh_.faces[f];
            const label first = mesh_.faces.offsets[f];
            for (std::size_t i = 0; i < face.size(); ++i)
                turnsBefore_[first + i] = recordedTurn(f, i);
        }
        // The angle a face may reach: its own plus a step's tolerance, but not past the worst
        // of the mesh before nor the cap (a face above them stays at its own), and the floor
        // in any case. cos(a + t) = cos a cos t - sin a sin t.
        const double capCosine = std::max(worstCosine, cosineCap_);
        const double cosTolerance = std::cos(stepToleranceDegrees * std::numbers::pi / 180);
        const double sinTolerance = std::sin(stepToleranceDegrees * std::numbers::pi / 180);
#pragma omp parallel for schedule(static) if (pd::worthThreads(nFaces))
        for (label f = 0; f < nFaces; ++f)
        {
            const double c = std::clamp(cosines[f], -1.0, 1.0);
            const double raised = c * cosTolerance - std::sqrt(1 - c * c) * sinTolerance;
            const double allowed = std::min(cosineFloor_, std::max(raised, capCosine));
            before_[f].allowedCosine = roundedDown(std::min(allowed, c));
        }
    }

    // The face's figures now; its skewness only where it is above `skewnessAllowed` (else
    // that), which spares most faces the walk round their points.
    struct Now
    {
        double cosine = 1, skewness = 0, flatness = 1;
        bool pyramidsPositive = true, tetsPositive = true;
    };
    Now figuresOf(label f, double skewnessAllowed) const
    {
        Now out;
        const label own = mesh_.owner[f];
        const bool internal = f < mesh_.nInternalFaces();
        const Vec3& S = g_.faceAreas[f];
        const Vec3& xf = g_.faceCentres[f];
        const Vec3 Cpf = xf - g_.cellCentres[own];
        out.pyramidsPositive = dot(S, Cpf) / 3 > 1e-10 * std::abs(g_.cellVolumes[own]);
        Vec3 d, towardNeighbour;
        if (internal)
        {
            const label nei = mesh_.neighbour[f];
            const Vec3& Cn = g_.cellCentres[nei];
            towardNeighbour = Cn - xf;
            if (!(dot(S, towardNeighbour) / 3 > 1e-10 * std::abs(g_.cellVolumes[nei])))
                out.pyramidsPositive = false;
            d = Cn - g_.cellCentres[own];
            out.cosine = check::nonOrthogonalityCosine(d, S);
        }
        else
        {
            const Vec3 n = normalised(S);
            d = n * dot(n, Cpf);
        }
        // check::skewness is at most |sv| / (floorFactor |d|).
        const double floorFactor = internal ? 0.2 : 0.4;
        out.skewness =
            check::skewnessBound(S, Cpf, d, floorFactor) <= skewnessAllowed
                ? skewnessAllowed
                : check::skewness(mesh_.faces[f], mesh_.points, xf, S, Cpf, d, floorFactor);
        const FaceSoundness sound =
            faceSoundness(mesh_.faces[f], mesh_.points, xf, S, Cpf,
                          internal ? &towardNeighbour : nullptr, flatnessFloor);
        out.tetsPositive = sound.tetsPositive;
        out.flatness = sound.flatness;
        return out;
    }

    CornerEdges cornerAt(label f, std::size_t i) const
    {
        const auto face = mesh_.faces[f];
        const std::size_t n = face.size();
        const Vec3& at = mesh_.points[face[i]];
        return {at - mesh_.points[face[(i + n - 1) % n]], mesh_.points[face[(i + 1) % n]] - at};
    }

    double turnAt(label f, std::size_t i) const
    {
        return cornerTurn(cornerAt(f, i), g_.faceAreas[f]);
    }

    // A corner's turn as worse() reads it: its sine, or 1 for a corner the squares alone show
    // to be convex beyond doubt (twice convexTurn; worse() then watches only its sign), which
    // spares most corners their three roots.
    float recordedTurn(label f, std::size_t i) const
    {
        const CornerEdges e = cornerAt(f, i);
        const Vec3& area = g_.faceAreas[f];
        const double turn = dot(cross(e.in, e.out), area);
        const double clearly = 2 * convexTurn;
        if (turn > 0 &&
            turn * turn > clearly * clearly * magSqr(e.in) * magSqr(e.out) * magSqr(area))
            return 1;
        return static_cast<float>(cornerTurn(e, area));
    }

    // Worse than before, beyond what worseningFloor allows.
    bool worse(label f) const
    {
        const FaceFigures& was = before_[f];
        const Now now = figuresOf(f, std::max<double>(was.skewness, skewnessFloor_));
        if (was.pyramidsPositive && !now.pyramidsPositive) return true;
        if (was.tetsPositive && !now.tetsPositive) return true;
        if (now.cosine < was.allowedCosine) return true;
        if (now.skewness > std::max<double>(was.skewness, skewnessFloor_)) return true;
        if (now.flatness < std::min(flatnessFloor, static_cast<double>(was.flatness))) return true;
        const auto face = mesh_.faces[f];
        const std::size_t n = face.size();
        const label first = mesh_.faces.offsets[f];
        for (std::size_t i = 0; i < n; ++i)
        {
            const double turnBefore = turnsBefore_[first + i];
            // A convex corner stays convex (its sign is enough); a concave one turns no
            // further back.
            if (turnBefore > convexTurn)
            {
                const CornerEdges e = cornerAt(f, i);
                if (!(dot(cross(e.in, e.out), g_.faceAreas[f]) > 0)) return true;
            }
            else if (turnAt(f, i) < turnBefore - convexTurn)
                return true;
        }
        return false;
    }

    std::vector<label> worseFaces(const std::vector<label>& candidates) const
    {
        const std::int64_t n = static_cast<std::int64_t>(candidates.size());
        Mask isWorse(candidates.size(), 0);
#pragma omp parallel for schedule(static) if (pd::worthThreads(n))
        for (std::int64_t i = 0; i < n; ++i) isWorse[i] = worse(candidates[i]);
        std::vector<label> out;
        for (std::int64_t i = 0; i < n; ++i)
            if (isWorse[i]) out.push_back(candidates[i]);
        return out;
    }

    // Every point moved at once toward the least-squares meeting point of the planes through
    // its internal faces' centres, each normal to the line between the face's cells' centres:
    // there each face through it would be orthogonal, were the centres to stay. Planes through
    // the faces' own centres turn the faces about them (the serial sweep this replaced aimed at
    // the point equidistant from the cells' centres, which moves the faces themselves and
    // fights the centres' own moves: 5.6 deg on the cube at size 0.05 at once, against 4.1).
    void moveToTargets(const std::vector<Vec3>& start, Mask& movedNow)
    {
        const label nPoints = mesh_.nPoints();
#pragma omp parallel for schedule(static) if (pd::worthThreads(nPoints))
        for (label p = 0; p < nPoints; ++p)
        {
            const PointFreedom freedom = freedom_[p];
            if (freedom.kind == PointFreedom::fixed) continue;
            Vec3 move;
            double shortest;
            if (!targetMove(p, start, move, shortest)) continue;
            if (freedom.kind == PointFreedom::inPlane)
                move -= dot(move, freedom.axis) * freedom.axis;
            else if (freedom.kind == PointFreedom::alongLine)
                move = dot(move, freedom.axis) * freedom.axis;
            if (!(mag(move) > negligibleMove * shortest)) continue;
            if (mag(move) > moveCap * shortest) move *= moveCap * shortest / mag(move);
            mesh_.points[p] = start[p] + move;
            movedNow[p] = 1;
        }
    }

    // The move to p's target, and p's shortest edge.
    bool targetMove(label p, const std::vector<Vec3>& start, Vec3& move, double& shortest) const
    {
        double m[3][3] = {};
        Vec3 rhs;
        int planes = 0;
        // The shortest edge's square, one root at the end: the root is monotonic, so the
        // same length as the shortest of the roots.
        double shortestSquared = std::numeric_limits<double>::infinity();
        const Vec3& x = start[p];
        for (label f : pointFaces_[p])
        {
            const auto face = mesh_.faces[f];
            const std::size_t n = face.size();
            const std::size_t i = std::find(face.begin(), face.end(), p) - face.begin();
            shortestSquared = std::min({shortestSquared, magSqr(start[face[(i + 1) % n]] - x),
                                        magSqr(start[face[(i + n - 1) % n]] - x)});
            if (f >= mesh_.nInternalFaces()) continue;
            const Vec3 d = g_.cellCentres[mesh_.neighbour[f]] - g_.cellCentres[mesh_.owner[f]];
            if (!(mag(d) > 0)) continue;
            const Vec3 normal = d / mag(d);
            const double offset = dot(normal, g_.faceCentres[f]);
            for (int a = 0; a < 3; ++a)
                for (int b = 0; b < 3; ++b) m[a][b] += normal[a] * normal[b];
            rhs += offset * normal;
            ++planes;
        }
        shortest = std::sqrt(shortestSquared);
        if (planes < 2) return false;
        const double weight = pull * (m[0][0] + m[1][1] + m[2][2]) / 3;
        for (int a = 0; a < 3; ++a) m[a][a] += weight;
        rhs += weight * x;
        Vec3 target;
        if (!solveSymmetric3(m, rhs, target)) return false;
        move = target - x;
        return true;
    }

    static bool solveSymmetric3(const double m[3][3], const Vec3& rhs, Vec3& x)
    {
        const auto det3 = [](const double a[3][3])
        {
            return a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) -
                   a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0]) +
                   a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
        };
        const double det = det3(m);
        const double scale = m[0][0] + m[1][1] + m[2][2];
        if (!(std::abs(det) > 1e-12 * scale * scale * scale)) return false;
        for (int k = 0; k < 3; ++k)
        {
            double a[3][3];
            for (int i = 0; i < 3; ++i)
                for (int j = 0; j < 3; ++j) a[i][j] = j == k ? rhs[i] : m[i][j];
            x[k] = det3(a) / det;
        }
        return true;
    }

    // The moves round the faces `worse` halved, after halvings taken back (the face's own
    // moved points where it has some, else those of its cells), the geometry made up to date
    // round them; the faces whose figures that changed, to test again. Halving first: a point
    // taken back all the way leaves the faces it shares with points still moved in a state
    // neither before nor after, which cascaded on a strongly scrambled block (every move
    // taken back at a floor of 5 deg).
    std::vector<label> takeBackAround(const std::vector<label>& worse,
                                      const std::vector<Vec3>& start, Mask& movedNow)
    {
        if (worse.empty()) return {};
        std::vector<label> back;
        for (label f : worse)
        {
            const std::size_t first = back.size();
            for (label p : mesh_.faces[f])
                if (movedNow[p]) back.push_back(p);
            if (back.size() > first) continue;
            const label cells[2] = {mesh_.owner[f],
                                    f < mesh_.nInternalFaces() ? mesh_.neighbour[f] : NO_INDEX};
            for (label c : cells)
                if (c != NO_INDEX)
                    for (label cf : cellFaces_[c])
                        for (label p : mesh_.faces[cf])
                            if (movedNow[p]) back.push_back(p);
        }
        sortUnique(back);
        for (label p : back)
        {
            // movedNow: 1 + the halvings so far.
            if (movedNow[p] > maxHalvings)
            {
                movedNow[p] = 0;
                mesh_.points[p] = start[p];
            }
            else
            {
                ++movedNow[p];
                mesh_.points[p] = start[p] + 0.5 * (mesh_.points[p] - start[p]);
            }
        }
        std::vector<label> faces, cells;
        for (label p : back)
            for (label f : pointFaces_[p]) faces.push_back(f);
        sortUnique(faces);
        const auto nFaces = static_cast<std::int64_t>(faces.size());
#pragma omp parallel for schedule(static) if (pd::worthThreads(nFaces))
        for (std::int64_t i = 0; i < nFaces; ++i)
        {
            const label f = faces[i];
            faceCentreAndArea(mesh_.faces[f], mesh_.points, g_.faceCentres[f], g_.faceAreas[f]);
        }
        for (label f : faces)
        {
            cells.push_back(mesh_.owner[f]);
            if (f < mesh_.nInternalFaces()) cells.push_back(mesh_.neighbour[f]);
        }
        sortUnique(cells);
        const auto nCells = static_cast<std::int64_t>(cells.size());
#pragma omp parallel for schedule(static) if (pd::worthThreads(nCells))
        for (std::int64_t i = 0; i < nCells; ++i)
        {
            const label c = cells[i];
            cellCentreAndVolume(c, mesh_.owner, cellFaces_[c], g_.faceCentres, g_.faceAreas,
                                g_.cellCentres[c], g_.cellVolumes[c]);
        }
        std::vector<label> retest;
        for (label c : cells)
            for (label f : cellFaces_[c]) retest.push_back(f);
        sortUnique(retest);
        return retest;
    }

    static void sortUnique(std::vector<label>& v)
    {
        std::sort(v.begin(), v.end());
        v.erase(std::unique(v.begin(), v.end()), v.end());
    }

    PolyMesh& mesh_;
    PolyMesh::Geometry& g_;
    const PointFreedoms& freedom_;
    const labelCompactList& pointFaces_;
    const labelCompactList& cellFaces_;
    const double cosineFloor_, cosineCap_, skewnessFloor_;
    std::vector<FaceFigures> before_; // (nFaces) at the start of the step
    std::vector<float> turnsBefore_;  // (faces' values) each corner's turn then
};

} // namespace

RelaxReport orthogonalisePoints(PolyMesh& mesh, const PointFreedoms& freedom,
                                const QualityLimits& limits, int sweeps)
{
    RelaxReport report;
    // The addressing first: the mesh's caches, built before its geometry is taken.
    (void)mesh.pointFaces();
    (void)mesh.cellFaces();
    PolyMesh::Geometry g = mesh.takeGeometry();
    Mask moved(mesh.nPoints(), 0);
    {
        OrthogonalisingStep mover(mesh, g, freedom, limits);
        for (int sweep = 0; sweep < sweeps; ++sweep)
        {
            ++report.sweeps;
            if (mover.step(moved) == 0) break;
        }
    }
    countMoved(moved, freedom, report);
    mesh.restoreGeometry(std::move(g));
    PD_PARANOID_ASSERT(geometryMatchesPoints(mesh));
    return report;
}

} // namespace pd
