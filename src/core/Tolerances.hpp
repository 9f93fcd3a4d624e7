#pragma once
// OpenFOAM's tolerances (double precision build), for the formulas that copy OpenFOAM's guards.
namespace pd
{

inline constexpr double VSMALL = 1e-300;
inline constexpr double ROOTVSMALL = 1e-150;
inline constexpr double SMALL = 1e-15;
inline constexpr double GREAT = 1e15;

} // namespace pd
