#pragma once
// Tetrahedron and triangle geometry: centroid, circumcentre, inradius, and the central points
// of thesis 4.3.1 (centroid, circumcentre, hybrid of Garimella with the minimum-distance rule).
// "thesis N.N": a section of G. Balafas, Polyhedral Mesh Generation for CFD-Analysis of Complex
// Structures (Master's thesis, 2014; ../shared/reference/).
#include "core/Vec3.hpp"

namespace pd
{

enum class CentreRule
{
    centroid,
    circumcentre,
    hybrid
};

double tetSignedVolume(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);

// Circumcentre of a tet; the centroid when the tet is degenerate (zero volume).
Vec3 tetCircumcentre(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);
double tetInradius(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);

Vec3 triangleCircumcentre(const Vec3& a, const Vec3& b, const Vec3& c);
double triangleInradius(const Vec3& a, const Vec3& b, const Vec3& c);

// Central point of a tet by `rule`. hybrid (eq. 4.1): C = Cd + u min(|CdCr|, rho |CdI|) with
// u = unit(Cr - Cd), I the exit point of the ray Cd->Cr from the tet and rho = 3 r_in / R_circ.
Vec3 tetCentre(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d, CentreRule rule);
// The same for a triangle, with rho = 2 r_in / R_circ and I on the triangle's boundary.
Vec3 triangleCentre(const Vec3& a, const Vec3& b, const Vec3& c, CentreRule rule);

} // namespace pd
