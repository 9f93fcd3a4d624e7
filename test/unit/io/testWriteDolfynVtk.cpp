// DOLFYN and VTK writers on a hex block: the files appear together, stock layout for hexes,
// the n-gon layout (and its reasons) for a polyhedral dual, non-orthogonality zero on a block.
#include "../meshes.hpp"
#include "dual/DualMesh.hpp"
#include "io/writeDolfyn.hpp"
#include "io/writeVtk.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace pd
{
namespace
{

namespace fs = std::filesystem;

std::string tempPrefix(const std::string& name)
{
    const fs::path dir = fs::temp_directory_path() / ("pd_writers_" + std::to_string(::getpid()));
    fs::create_directories(dir);
    return (dir / name).string();
}

std::string slurp(const std::string& path)
{
    std::ifstream in(path);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

TEST(WriteDolfyn, HexBlockStockLayout)
{
    const PolyMesh m = test::hexBlock(2);
    const std::string name = tempPrefix("block");
    DolfynReport report;
    writeDolfyn(m, name, DolfynOptions{}, report);
    EXPECT_FALSE(report.ngon);
    EXPECT_EQ(report.polyhedra, 0);
    EXPECT_EQ(report.files.size(), 5u);
    for (const char* ext : {".dge", ".vrt", ".cel", ".bnd", ".inp"})
        EXPECT_TRUE(fs::exists(name + ext)) << ext;
    const std::string dge = slurp(name + ".dge");
    EXPECT_EQ(dge.substr(0, 13), "dolfyn asc g\n");
    EXPECT_NE(dge.find("\ncf: cell faces\n"), std::string::npos);
    EXPECT_EQ(dge.substr(dge.size() - 4), "eof\n");
    EXPECT_TRUE(describeDolfyn(report, DolfynOptions{}).warnings.empty());
}

TEST(WriteDolfyn, PolyhedralDualNgonLayoutWithWarnings)
{
    const PolyMesh primal = test::cubeOfSixTets();
    DualReport dualReport;
    const PolyMesh dual = buildDualMesh(primal, DualOptions{}, dualReport);
    const std::string name = tempPrefix("dual");
    DolfynOptions options;
    options.binary = true;
    DolfynReport report;
    writeDolfyn(dual, name, options, report);
    EXPECT_TRUE(report.ngon);
    EXPECT_EQ(report.faceLimit, 12);
    EXPECT_GT(report.cellsWithNgonFaces, 0);
    EXPECT_EQ(report.files.size(), 1u); // polyhedra: no .cel
    EXPECT_FALSE(fs::exists(name + ".cel"));
    const DolfynMessages messages = describeDolfyn(report, options);
    ASSERT_FALSE(messages.warnings.empty());
    EXPECT_NE(messages.warnings[0].find(std::to_string(report.cellsWithNgonFaces) +
                                        " cells have faces with more than 4"),
              std::string::npos);
    const std::string dge = slurp(name + ".dge");
    EXPECT_NE(dge.find("dolfyn bin g"), std::string::npos);
    EXPECT_NE(dge.find("fcn:"), std::string::npos);
}

TEST(WriteVtk, FilesAndNonOrthogonality)
{
    const PolyMesh m = test::hexBlock(2);
    const std::string vtu = tempPrefix("block.vtu");
    writeVtk(m, vtu);
    EXPECT_TRUE(fs::exists(vtu));
    EXPECT_EQ(vtkBoundaryPath(vtu), tempPrefix("block_boundary.vtp"));
    EXPECT_TRUE(fs::exists(vtkBoundaryPath(vtu)));
    EXPECT_NE(slurp(vtu).find("Name=\"faceoffsets\""), std::string::npos);
    for (double angle : cellMaxNonOrthogonality(m)) EXPECT_NEAR(angle, 0.0, 1e-6);
    EXPECT_EQ(vtkBoundaryPath("x"), "x_boundary.vtp");
}

} // namespace
} // namespace pd
