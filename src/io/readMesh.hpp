#pragma once
// Reads any supported input into a PolyMesh: a Gmsh .msh file, a NETGEN .vol/.neu file, or an
// OpenFOAM case / polyMesh directory.
#include "mesh/PolyMesh.hpp"
#include "mesh/ShapeMesh.hpp"

#include <string>

namespace pd
{

// Which reader read the input: what callers test (the format string is for people).
enum class InputKind
{
    gmsh,
    netgenVol,
    netgenNeutral,
    foamPolyMesh
};

struct InputReport
{
    InputKind kind = InputKind::gmsh;
    std::string format; // "Gmsh 2.2 ASCII", "OpenFOAM polyMesh", ...
    label higherOrderElements = 0;
    ConversionReport conversion;
};

// order: how a Gmsh or NETGEN mesh's points and cells are numbered (an OpenFOAM mesh keeps its
// own).
PolyMesh readMesh(const std::string& path, InputReport& report, MeshOrder order = MeshOrder::input);

} // namespace pd
