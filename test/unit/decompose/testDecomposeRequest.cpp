#include "core/Error.hpp"
#include "decompose/decomposeRequest.hpp"
#include "io/decomposeParDict.hpp"

#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <unistd.h>

using namespace pd;
namespace fs = std::filesystem;

namespace
{

// A fresh case directory with the given system/decomposeParDict ("" for none).
std::string caseWithDict(const std::string& name, const std::string& text)
{
    const fs::path dir =
        fs::temp_directory_path() / ("pdDecomposeRequest." + std::to_string(::getpid())) / name;
    fs::remove_all(dir);
    fs::create_directories(dir / "system");
    if (!text.empty()) std::ofstream(dir / "system" / "decomposeParDict") << text;
    return dir.string();
}

} // namespace

TEST(decomposeRequest, commandLineDictionaryAndTheirConflicts)
{
    const std::string none = caseWithDict("none", "");
    EXPECT_EQ(decomposeRequest(none, 4, "").nProcs, 4);
    EXPECT_EQ(decomposeRequest(none, 4, "").method, PartitionMethod::graph);
    EXPECT_EQ(decomposeRequest(none, 4, "morton").method, PartitionMethod::morton);
    EXPECT_TRUE(decomposeRequest(none, 4, "").writeDict);
    EXPECT_THROW(decomposeRequest(none, 0, ""), UsageError); // no N anywhere
    EXPECT_THROW(decomposeRequest(none, 4, "simple"), UsageError);

    // The user's: N and method from it (nested dictionaries and comments ignored), kept.
    const std::string users = caseWithDict(
        "users", "FoamFile { version 2.0; object decomposeParDict; }\n"
                 "// numberOfSubdomains 9;\nnumberOfSubdomains 3;\n"
                 "multiLevelCoeffs { level0 { numberOfSubdomains 5; method simple; } }\n"
                 "method   scotch;\n");
    const DecomposeRequest fromDict = decomposeRequest(users, 0, "");
    EXPECT_EQ(fromDict.nProcs, 3);
    EXPECT_EQ(fromDict.method, PartitionMethod::graph);
    EXPECT_FALSE(fromDict.writeDict);
    EXPECT_THROW(decomposeRequest(users, 2, ""), UsageError);
    const std::string hierarchical =
        caseWithDict("hierarchical", "numberOfSubdomains 2;\nmethod hierarchical;\n");
    EXPECT_THROW(decomposeRequest(hierarchical, 2, ""), UsageError);
    EXPECT_EQ(decomposeRequest(hierarchical, 2, "morton").method, PartitionMethod::morton);

    // Ours, from an earlier run: replaced by whatever the command line asks.
    const std::string ours = caseWithDict("ours", "");
    writeDecomposeParDict(ours, 4, "test");
    const auto read = readDecomposeParDict(ours);
    ASSERT_TRUE(read);
    EXPECT_EQ(read->numberOfSubdomains, 4);
    EXPECT_EQ(read->method, "manual");
    EXPECT_TRUE(read->writtenByPolyDual);
    EXPECT_EQ(decomposeRequest(ours, 2, "").nProcs, 2);
    EXPECT_TRUE(decomposeRequest(ours, 2, "").writeDict);
    fs::remove_all(fs::path(ours).parent_path());
}
