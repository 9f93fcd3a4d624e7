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

double faceSkewnessAbove(const PolyMesh& mesh, label f, double atMost)
{
    const auto& S = mesh.faceAreas();
    const auto& xf = mesh.faceCentres();
    const auto& C = mesh.cellCentres();
    const Vec3 Cpf = xf[f] - C[mesh.owner[f]];
    const bool internal = f < mesh.nInternalFaces();
    const Vec3 n = internal ? Vec3{} : normalised(S[f]);
    const Vec3 d = internal ? C[mesh.neighbour[f]] - C[mesh.owner[f]] : n * dot(n, Cpf);
    const double floorFactor = internal ? 0.2 : 0.4;
    // skewness's own first steps: its normaliser is at least this floor, the division
    // monotonic, so the quotient bounds the figure.
    const Vec3 sv = Cpf - (dot(S[f], Cpf) / (dot(S[f], d) + ROOTVSMALL)) * d;
    const double bound = mag(sv) / (floorFactor * mag(d) + ROOTVSMALL);
    if (bound <= atMost) return bound;
    return skewness(mesh.faces[f], mesh.points, xf[f], S[f], Cpf, d, floorFactor);
}

double faceSkewness(const PolyMesh& mesh, label f)
{
    const auto& S = mesh.faceAreas();
    const auto& xf = mesh.faceCentres();
    const auto& C = mesh.cellCentres();
    const Vec3 Cpf = xf[f] - C[mesh.owner[f]];
    if (f < mesh.nInternalFaces())
        return skewness(mesh.faces[f], mesh.points, xf[f], S[f], Cpf,
                        C[mesh.neighbour[f]] - C[mesh.owner[f]], 0.2);
    const Vec3 n = normalised(S[f]);
    return skewness(mesh.faces[f], mesh.points, xf[f], S[f], Cpf, n * dot(n, Cpf), 0.4);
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
