#include "io/readMesh.hpp"
#include "core/Profile.hpp"

#include "core/Error.hpp"
#include "io/foamMesh.hpp"
#include "io/readGmsh.hpp"
#include "io/readNetgen.hpp"

#include <filesystem>

namespace pd
{

namespace fs = std::filesystem;

PolyMesh readMesh(const std::string& path, InputReport& report, MeshOrder order)
{
    if (!fs::exists(path)) throw InputError(path, 0, "no such file or directory");
    if (fs::is_directory(path))
    {
        report.kind = InputKind::foamPolyMesh;
        report.format = "OpenFOAM polyMesh";
        return readFoamMesh(path);
    }
    const std::string ext = fs::path(path).extension().string();
    if (ext == ".msh")
    {
        GmshInfo info;
        ShapeMesh shapes = [&]
        {
            PD_PROFILE("parse Gmsh file");
            return readGmsh(path, info);
        }();
        report.kind = InputKind::gmsh;
        report.format = std::string("Gmsh ") + (info.version < 4 ? "2.2" : "4.1") +
                        (info.binary ? " binary" : " ASCII");
        report.higherOrderElements = info.higherOrderElements;
        PD_PROFILE("faces from elements");
        return polyMeshFromShapes(std::move(shapes), path, report.conversion, order);
    }
    if (ext == ".vol" || ext == ".neu")
    {
        NetgenInfo info;
        ShapeMesh shapes =
            ext == ".vol" ? readNetgenVol(path, info) : readNetgenNeutral(path, info);
        report.kind = ext == ".vol" ? InputKind::netgenVol : InputKind::netgenNeutral;
        report.format = ext == ".vol" ? "NETGEN .vol" : "NETGEN neutral";
        report.higherOrderElements = info.higherOrderElements;
        return polyMeshFromShapes(std::move(shapes), path, report.conversion, order);
    }
    throw InputError(path, 0,
                     "unknown input format '" + ext +
                         "': expected .msh, .vol, .neu or an OpenFOAM case directory");
}

} // namespace pd
