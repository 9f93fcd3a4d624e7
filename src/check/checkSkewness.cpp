#include "check/checks.hpp"

#include <algorithm>
#include <cmath>

namespace pd::check
{

double skewness(std::span<const label> face, const std::vector<Vec3>& points, const Vec3& xf,
                const Vec3& S, const Vec3& Cpf, const Vec3& d, double floorFactor)
{
    const Vec3 sv = Cpf - (dot(S, Cpf) / (dot(S, d) + ROOTVSMALL)) * d;
    const Vec3 svHat = sv / (mag(sv) + ROOTVSMALL);
    double fd = floorFactor * mag(d) + ROOTVSMALL;
    for (label v : face) fd = std::max(fd, std::abs(dot(svHat, points[v] - xf)));
    return mag(sv) / fd;
}

double skewnessBound(const Vec3& S, const Vec3& Cpf, const Vec3& d, double floorFactor)
{
    return mag(skewnessVector(S, Cpf, d)) / (floorFactor * mag(d) + ROOTVSMALL);
}

namespace
{

// What skewness takes for face f besides its loop: Cpf, d (to the neighbour's centre, or on the
// boundary to the owner's mirror image) and the normalisation floor.
struct SkewnessFrame
{
    Vec3 Cpf, d;
    double floorFactor;
};

SkewnessFrame skewnessFrame(const PolyMesh& mesh, label f)
{
    const auto& S = mesh.faceAreas();
    const auto& C = mesh.cellCentres();
    const Vec3 Cpf = mesh.faceCentres()[f] - C[mesh.owner[f]];
    if (f < mesh.nInternalFaces()) return {Cpf, C[mesh.neighbour[f]] - C[mesh.owner[f]], 0.2};
    const Vec3 n = normalised(S[f]);
    return {Cpf, n * dot(n, Cpf), 0.4};
}

} // namespace

double faceSkewnessAbove(const PolyMesh& mesh, label f, double atMost)
{
    const SkewnessFrame frame = skewnessFrame(mesh, f);
    const Vec3& S = mesh.faceAreas()[f];
    if (skewnessBoundSurelyBelow(skewnessVector(S, frame.Cpf, frame.d), frame.d, frame.floorFactor,
                                 atMost))
        return atMost;
    const double bound = skewnessBound(S, frame.Cpf, frame.d, frame.floorFactor);
    if (bound <= atMost) return bound;
    return skewness(mesh.faces[f], mesh.points, mesh.faceCentres()[f], S, frame.Cpf, frame.d,
                    frame.floorFactor);
}

double faceSkewness(const PolyMesh& mesh, label f)
{
    const SkewnessFrame frame = skewnessFrame(mesh, f);
    return skewness(mesh.faces[f], mesh.points, mesh.faceCentres()[f], mesh.faceAreas()[f],
                    frame.Cpf, frame.d, frame.floorFactor);
}

SkewnessReport checkSkewness(const PolyMesh& mesh, double threshold)
{
    SkewnessReport r;
    r.skewness.resize(mesh.nFaces());
    r.maxSkewness = mesh.nFaces() ? -1e300 : 0;
    for (label f = 0; f < mesh.nFaces(); ++f)
    {
        const double s = faceSkewness(mesh, f);
        r.skewness[f] = s;
        r.maxSkewness = std::max(r.maxSkewness, s);
        if (s > threshold) r.faces.push_back(f);
    }
    r.failed = !r.faces.empty();
    return r;
}

} // namespace pd::check
