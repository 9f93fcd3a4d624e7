#pragma once
// checkPolyMesh's driver: runs the checks of checks.hpp in checkMesh's order, counts failures
// as checkMesh -allGeometry -allTopology does, and renders the report (checkMesh's layout),
// a JSON file with every figure, and a VTK file of the offending cells.
#include "check/checks.hpp"

#include <string>
#include <utility>
#include <vector>

namespace pd::check
{

struct MeshCheckOptions
{
    bool allGeometry = false;
    bool allTopology = false;
};

// What one check found, in a form the JSON and VTK writers share.
struct CheckOutcome
{
    std::string name;       // e.g. "nonOrthogonality"
    bool failed = false;    // the check reports a problem
    bool counted = false;   // ... and checkMesh counts it as failed
    std::string entity;     // "cells", "faces" or "points"
    std::vector<label> ids; // offending entities, ascending
    std::vector<std::pair<std::string, double>> figures;
};

// A patch or zone of the mesh checked, as the JSON lists it.
struct NamedEntitySet
{
    std::string name; // as read: any bytes (JSON escapes them)
    std::string type; // patch type ("wall", ...); empty for zones
    label size = 0;   // faces (patches, faceZones) or cells (cellZones)
};

struct MeshCheckResult
{
    std::string text;                                  // the report, checkMesh's layout
    label nFailedChecks = 0;                           // as "Failed N mesh checks."
    std::vector<CheckOutcome> checks;                  // every check run, in report order
    std::vector<std::pair<std::string, double>> stats; // mesh statistics (counts, volume)
    CellShapesReport shapes;
    std::vector<NamedEntitySet> patches, faceZones, cellZones;
    bool ok() const { return nFailedChecks == 0; }
    const CheckOutcome* find(const std::string& name) const;
};

// `s` as a JSON string literal, quotes included.
std::string jsonString(const std::string& s);

// Runs every check that `options` selects on `mesh`.
MeshCheckResult runMeshChecks(const PolyMesh& mesh, const MeshCheckOptions& options);

// Every figure and id of `result`, and its patches and zones, as JSON (RFC 8259: names are
// escaped, control characters as \u00XX, bytes that are not UTF-8 as U+FFFD).
void writeCheckJson(const MeshCheckResult& result, const std::string& file);

// The cells that failed a check (cell checks, and both cells of failed faces) as a VTK
// unstructured grid of polyhedra (.vtu, ASCII), with the cell id and one 0/1 array per failed
// check. Returns the number of cells written.
label writeOffendingCellsVtu(const PolyMesh& mesh, const MeshCheckResult& result,
                             const std::string& file);

} // namespace pd::check
