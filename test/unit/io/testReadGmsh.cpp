// The Gmsh reader on tiny hand-written files: two tets sharing a face, with a physical surface
// and a physical volume, in msh 2.2 and 4.1 ASCII; and a malformed line's file:line error.
#include "core/Error.hpp"
#include "io/readGmsh.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <unistd.h>

namespace pd
{
namespace
{

std::string writeFile(const std::string& name, const std::string& text)
{
    const auto path = std::filesystem::temp_directory_path() /
                      ("pd_gmsh_" + std::to_string(::getpid()) + "_" + name);
    std::ofstream(path) << text;
    return path.string();
}

// Points 1 2 3 span the shared face, 4 lies below it and 5 above; tets 7 and 8 in Gmsh's
// positive orientation; the six outer triangles in physical surface 1 "walls", the tets in
// physical volume 2 "fluid".
const char* twoTets22 = R"($MeshFormat
2.2 0 8
$EndMeshFormat
$PhysicalNames
2
2 1 "walls"
3 2 "fluid"
$EndPhysicalNames
$Nodes
5
1 0 0 0
2 1 0 0
3 0 1 0
4 0.2 0.2 -1
5 0.2 0.2 1
$EndNodes
$Elements
8
1 2 2 1 1 1 2 4
2 2 2 1 1 2 3 4
3 2 2 1 1 3 1 4
4 2 2 1 1 1 2 5
5 2 2 1 1 2 3 5
6 2 2 1 1 3 1 5
7 4 2 2 1 1 2 3 5
8 4 2 2 1 1 3 2 4
$EndElements
)";

// The same mesh in msh 4.1: surface entity 1 (physical 1), volume entity 1 (physical 2).
const char* twoTets41 = R"($MeshFormat
4.1 0 8
$EndMeshFormat
$PhysicalNames
2
2 1 "walls"
3 2 "fluid"
$EndPhysicalNames
$Entities
0 0 1 1
1 -1 -1 -2 2 2 2 1 1 0
1 -1 -1 -2 2 2 2 1 2 1 1
$EndEntities
$Nodes
1 5 1 5
3 1 0 5
1
2
3
4
5
0 0 0
1 0 0
0 1 0
0.2 0.2 -1
0.2 0.2 1
$EndNodes
$Elements
2 8 1 8
2 1 2 6
1 1 2 4
2 2 3 4
3 3 1 4
4 1 2 5
5 2 3 5
6 3 1 5
3 1 4 2
7 1 2 3 5
8 1 3 2 4
$EndElements
)";

void expectTwoTets(const ShapeMesh& mesh)
{
    EXPECT_EQ(mesh.points.size(), 5u);
    ASSERT_EQ(mesh.cellShape.size(), 2u);
    EXPECT_EQ(mesh.cellShape[0], CellShape::tet);
    EXPECT_EQ(mesh.cellShape[1], CellShape::tet);
    EXPECT_EQ(mesh.cellVertices.size(), 2);
    EXPECT_EQ(mesh.cellVertices.rowSize(0), 4u);
    EXPECT_EQ(mesh.boundaryFaces.size(), 6);
    EXPECT_EQ(mesh.patchNames, std::vector<std::string>{"walls"});
    for (label patch : mesh.boundaryPatch) EXPECT_EQ(patch, 0);
    EXPECT_EQ(mesh.regionNames, std::vector<std::string>{"fluid"});
    ASSERT_EQ(mesh.cellRegion.size(), 2u);
    EXPECT_EQ(mesh.cellRegion[0], 0);
    EXPECT_EQ(mesh.cellRegion[1], 0);
}

TEST(ReadGmsh, Msh22TwoTets)
{
    GmshInfo info;
    const ShapeMesh mesh = readGmsh(writeFile("two22.msh", twoTets22), info);
    EXPECT_EQ(info.version, 2.2);
    EXPECT_FALSE(info.binary);
    EXPECT_EQ(info.nodesRead, 5);
    EXPECT_EQ(info.higherOrderElements, 0);
    expectTwoTets(mesh);
}

TEST(ReadGmsh, Msh41TwoTets)
{
    GmshInfo info;
    const ShapeMesh mesh = readGmsh(writeFile("two41.msh", twoTets41), info);
    EXPECT_EQ(info.version, 4.1);
    EXPECT_FALSE(info.binary);
    EXPECT_EQ(info.nodesRead, 5);
    expectTwoTets(mesh);
}

// A line that is not what its section expects: the error names the file and that line.
void expectErrorAtLine(const std::string& name, std::string text, const std::string& good,
                       const std::string& bad, long line)
{
    const std::size_t at = text.find(good);
    ASSERT_NE(at, std::string::npos);
    text.replace(at, good.size(), bad);
    const std::string path = writeFile(name, text);
    GmshInfo info;
    try
    {
        readGmsh(path, info);
        FAIL() << "no InputError for " << bad;
    }
    catch (const InputError& e)
    {
        EXPECT_EQ(e.file(), path);
        EXPECT_EQ(e.line(), line) << e.what();
        EXPECT_NE(std::string(e.what()).find(path + ":" + std::to_string(line) + ":"),
                  std::string::npos)
            << e.what();
    }
}

TEST(ReadGmsh, Msh22MalformedNodeNamesItsLine)
{
    expectErrorAtLine("bad22.msh", twoTets22, "3 0 1 0\n", "3 0 x 0\n", 13);
}

TEST(ReadGmsh, Msh22MalformedElementNamesItsLine)
{
    expectErrorAtLine("bad22e.msh", twoTets22, "7 4 2 2 1 1 2 3 5\n", "7 4 2 2 1 1 2 3 z\n", 25);
}

TEST(ReadGmsh, Msh41MalformedNodeNamesItsLine)
{
    expectErrorAtLine("bad41.msh", twoTets41, "0 1 0\n", "0 1 y\n", 24);
}

// Sections of several MB, whose end tags are searched for by all threads in 1 MB windows: a
// skipped section whose end tag lies across a window's seam or at a round's start, and a node
// list of 3 MB.
TEST(ReadGmsh, Msh22EndTagsOfBigSectionsAcrossSearchWindows)
{
    constexpr std::size_t window = std::size_t{1} << 20;
    const std::string text = twoTets22;
    const std::size_t nodesAt = text.find("$Nodes");
    for (std::size_t tagAt : {window - 3, 2 * window - 3, 2 * window, 4 * window + 1})
    {
        std::string junk = "$Junk\n";
        const std::string line(63, 'x');
        while (junk.size() - 6 + line.size() + 1 <= tagAt) junk += line + "\n";
        junk += std::string(tagAt - (junk.size() - 6), 'y') + "$EndJunk\n";
        const std::string withJunk = text.substr(0, nodesAt) + junk + text.substr(nodesAt);
        GmshInfo info;
        expectTwoTets(readGmsh(writeFile("junk22.msh", withJunk), info));
    }
    std::string manyNodes = text.substr(0, nodesAt) + "$Nodes\n150005\n";
    for (int i = 1; i <= 5; ++i)
    {
        const std::size_t at = text.find("\n" + std::to_string(i) + " ", text.find("$Nodes"));
        manyNodes += text.substr(at + 1, text.find('\n', at + 1) - at);
    }
    for (int i = 6; i <= 150005; ++i) manyNodes += std::to_string(i) + " 0.5 0.25 0.125\n";
    manyNodes += text.substr(text.find("$EndNodes"));
    ASSERT_GT(manyNodes.size(), 2 * window);
    GmshInfo info;
    const ShapeMesh mesh = readGmsh(writeFile("many22.msh", manyNodes), info);
    EXPECT_EQ(info.nodesRead, 150005);
    EXPECT_EQ(mesh.points.size(), 150005u);
    EXPECT_EQ(mesh.points[4].z, 1.0);
    EXPECT_EQ(mesh.cellShape.size(), 2u);
}

} // namespace
} // namespace pd
