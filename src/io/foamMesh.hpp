#pragma once
// OpenFOAM polyMesh directories: points, faces, owner, neighbour, boundary, cellZones,
// faceZones; ASCII or binary ("arch" LSB, label=32, scalar=64), optionally gzip-compressed.
#include "mesh/PolyMesh.hpp"

#include <string>

namespace pd
{

enum class FoamFormat
{
    ascii,
    binary
};

struct FoamWriteOptions
{
    FoamFormat format = FoamFormat::binary;
    bool compress = false;
    std::string note;   // appended to the header note of owner (e.g. the producing command)
    std::string region; // non-empty: write constant/<region>/polyMesh (multi-region cases)
};

// Writes `mesh` to `caseDir`/constant[/region]/polyMesh atomically: into a temporary directory
// beside it, renamed into place at the end (a failure leaves any previous mesh untouched).
void writeFoamMesh(const PolyMesh& mesh, const std::string& caseDir,
                   const FoamWriteOptions& options);

// Writes into an existing directory `dir` (no atomic rename): used by writeFoamMesh.
void writeFoamMeshFiles(const PolyMesh& mesh, const std::string& dir,
                        const FoamWriteOptions& options);

// Writes the labelList file `path` (.gz appended when compressed) in the options' format, with
// the header's object `object` (empty: the file name) and location `location`: e.g.
// decomposePar's addressing files.
void writeLabelList(const std::string& path, const std::vector<label>& list,
                    const FoamWriteOptions& options, const std::string& object = "",
                    const std::string& location = "constant/polyMesh");

// Reads a polyMesh: `path` is a case directory (reads constant/polyMesh) or a polyMesh
// directory. Each file may be plain or .gz, ASCII or binary. Throws InputError.
PolyMesh readFoamMesh(const std::string& path);

// The polyMesh directory a case path refers to, or "" when it has none.
std::string foamMeshDirectory(const std::string& path);

} // namespace pd
