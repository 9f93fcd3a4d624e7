#include "geometry/Simplex.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace pd
{

double tetSignedVolume(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d)
{
    return dot(b - a, cross(c - a, d - a)) / 6.0;
}

Vec3 tetCircumcentre(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d)
{
    // Solve 2 (p_i - a) . x = |p_i - a|^2 relative to a (Cramer via cross products).
    const Vec3 u = b - a, v = c - a, w = d - a;
    const double det = 2.0 * dot(u, cross(v, w));
    const Vec3 centroid = (a + b + c + d) / 4.0;
    const double scale = magSqr(u) + magSqr(v) + magSqr(w);
    if (std::abs(det) <= 1e-14 * scale * std::sqrt(scale))
        return centroid; // scale^1.5, without pow
    const Vec3 x =
        (magSqr(u) * cross(v, w) + magSqr(v) * cross(w, u) + magSqr(w) * cross(u, v)) / det;
    return a + x;
}

double tetInradius(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d)
{
    const double volume = std::abs(tetSignedVolume(a, b, c, d));
    const double area = 0.5 * (mag(cross(b - a, c - a)) + mag(cross(b - a, d - a)) +
                               mag(cross(c - a, d - a)) + mag(cross(c - b, d - b)));
    return area > 0 ? 3.0 * volume / area : 0.0;
}

Vec3 triangleCircumcentre(const Vec3& a, const Vec3& b, const Vec3& c)
{
    const Vec3 u = b - a, v = c - a;
    const Vec3 n = cross(u, v);
    const double n2 = magSqr(n);
    if (n2 <= 1e-28 * magSqr(u) * magSqr(v)) return (a + b + c) / 3.0;
    return a + (magSqr(u) * cross(v, n) + magSqr(v) * cross(n, u)) / (2.0 * n2);
}

double triangleInradius(const Vec3& a, const Vec3& b, const Vec3& c)
{
    const double area = 0.5 * mag(cross(b - a, c - a));
    const double perimeter = mag(b - a) + mag(c - b) + mag(a - c);
    return perimeter > 0 ? 2.0 * area / perimeter : 0.0;
}

namespace
{

// Distance along unit u from the centroid (barycentric 1/n each) to the simplex boundary,
// given each barycentric coordinate's rate of change along u.
template <int N> double exitDistance(const double (&rate)[N])
{
    double t = std::numeric_limits<double>::infinity();
    for (double r : rate)
        if (r < 0) t = std::min(t, -(1.0 / N) / r);
    return t;
}

} // namespace

Vec3 tetCentre(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d, CentreRule rule)
{
    const Vec3 centroid = (a + b + c + d) / 4.0;
    if (rule == CentreRule::centroid) return centroid;
    if (rule == CentreRule::circumcentre) return tetCircumcentre(a, b, c, d);

    // The hybrid rule. The circumcentre, the barycentric gradients and the inradius are
    // tetCircumcentre's, tetInradius's and the gradients' own expressions, evaluated once on
    // the four face vectors they share (a cross product and its operands swapped are exact
    // negatives): the same bits for a third of the work.
    const Vec3 u = b - a, v = c - a, w = d - a;
    const Vec3 faceA = cross(d - b, c - b), faceB = cross(v, w), faceC = cross(w, u),
               faceD = cross(u, v);
    const double tripleProduct = dot(u, faceB);
    Vec3 circum = centroid;
    {
        const double det = 2.0 * tripleProduct;
        const double scale = magSqr(u) + magSqr(v) + magSqr(w);
        if (!(std::abs(det) <= 1e-14 * scale * std::sqrt(scale)))
            circum = a + (magSqr(u) * faceB + magSqr(v) * faceC + magSqr(w) * faceD) / det;
    }
    const Vec3 toCircum = circum - centroid;
    const double dist = mag(toCircum);
    const double volume6 = 6.0 * (tripleProduct / 6.0);
    if (dist == 0 || volume6 == 0) return centroid;
    const Vec3 direction = toCircum / dist;
    // Barycentric coordinate k is the volume of the tet with vertex k replaced by x, over V;
    // its gradient is (face area vector opposite k, pointing inwards) / (3V).
    const double rate[4] = {dot(faceA / volume6, direction), dot(faceB / volume6, direction),
                            dot(faceC / volume6, direction), dot(faceD / volume6, direction)};
    const double toBoundary = exitDistance(rate);
    const double circumRadius = mag(circum - a);
    const double area = 0.5 * (mag(faceD) + mag(faceC) + mag(faceB) + mag(faceA));
    const double inradius = area > 0 ? 3.0 * std::abs(tripleProduct / 6.0) / area : 0.0;
    const double rho = circumRadius > 0 ? std::clamp(3.0 * inradius / circumRadius, 0.0, 1.0) : 0.0;
    return centroid + direction * std::min(dist, rho * toBoundary);
}

Vec3 triangleCentre(const Vec3& a, const Vec3& b, const Vec3& c, CentreRule rule)
{
    const Vec3 centroid = (a + b + c) / 3.0;
    if (rule == CentreRule::centroid) return centroid;
    const Vec3 circum = triangleCircumcentre(a, b, c);
    if (rule == CentreRule::circumcentre) return circum;

    const Vec3 toCircum = circum - centroid;
    const double dist = mag(toCircum);
    const Vec3 n = cross(b - a, c - a);
    const double n2 = magSqr(n);
    if (dist == 0 || n2 == 0) return centroid;
    const Vec3 u = toCircum / dist;
    // In-plane barycentric gradients: grad(lambda_a) = n x (c - b) / |n|^2, etc.
    const double rate[3] = {dot(cross(n, c - b), u) / n2, dot(cross(n, a - c), u) / n2,
                            dot(cross(n, b - a), u) / n2};
    const double toBoundary = exitDistance(rate);
    const double circumRadius = mag(circum - a);
    const double rho = circumRadius > 0
                           ? std::clamp(2.0 * triangleInradius(a, b, c) / circumRadius, 0.0, 1.0)
                           : 0.0;
    return centroid + u * std::min(dist, rho * toBoundary);
}

} // namespace pd
