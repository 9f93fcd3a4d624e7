#pragma once
// Vec3: a 3D point or vector of doubles (OpenFOAM's vector).
#include <cmath>

namespace pd
{

struct Vec3
{
    double x = 0, y = 0, z = 0;

    constexpr Vec3() = default;
    constexpr Vec3(double xx, double yy, double zz) : x(xx), y(yy), z(zz) {}

    constexpr double operator[](int i) const { return i == 0 ? x : (i == 1 ? y : z); }
    constexpr double& operator[](int i) { return i == 0 ? x : (i == 1 ? y : z); }

    constexpr Vec3& operator+=(const Vec3& b)
    {
        x += b.x;
        y += b.y;
        z += b.z;
        return *this;
    }
    constexpr Vec3& operator-=(const Vec3& b)
    {
        x -= b.x;
        y -= b.y;
        z -= b.z;
        return *this;
    }
    constexpr Vec3& operator*=(double s)
    {
        x *= s;
        y *= s;
        z *= s;
        return *this;
    }
    constexpr Vec3& operator/=(double s)
    {
        x /= s;
        y /= s;
        z /= s;
        return *this;
    }
    constexpr bool operator==(const Vec3&) const = default;
};

constexpr Vec3 operator+(Vec3 a, const Vec3& b)
{
    return a += b;
}
constexpr Vec3 operator-(Vec3 a, const Vec3& b)
{
    return a -= b;
}
constexpr Vec3 operator-(const Vec3& a)
{
    return {-a.x, -a.y, -a.z};
}
constexpr Vec3 operator*(Vec3 a, double s)
{
    return a *= s;
}
constexpr Vec3 operator*(double s, Vec3 a)
{
    return a *= s;
}
constexpr Vec3 operator/(Vec3 a, double s)
{
    return a /= s;
}

constexpr double dot(const Vec3& a, const Vec3& b)
{
    return a.x * b.x + a.y * b.y + a.z * b.z;
}
constexpr Vec3 cross(const Vec3& a, const Vec3& b)
{
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline double mag(const Vec3& a)
{
    return std::sqrt(dot(a, a));
}
constexpr double magSqr(const Vec3& a)
{
    return dot(a, a);
}
// Unit vector; the zero vector stays zero (OpenFOAM's normalised with VSMALL guard).
inline Vec3 normalised(const Vec3& a)
{
    const double m = mag(a);
    return m > 1e-300 ? a / m : Vec3{};
}
inline Vec3 cmptMag(const Vec3& a)
{
    return {std::abs(a.x), std::abs(a.y), std::abs(a.z)};
}

} // namespace pd
