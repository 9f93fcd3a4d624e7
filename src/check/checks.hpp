#pragma once
// The mesh checks of checkPolyMesh: OpenFOAM v1912 checkMesh's checks (primitiveMeshCheck,
// polyMeshCheck, polyMeshTetDecomposition, checkTopology) with its formulas and thresholds,
// plus polyhedral checks checkMesh lacks. Each check is a free function (one per file) that
// takes a PolyMesh and returns a small report: the figures checkMesh prints and the ids of the
// offending cells, faces or points (ascending, unique). `failed` is what checkMesh's check
// returns; whether a failure counts towards "Failed N mesh checks" is decided by the caller
// (meshCheckReport.hpp), as in checkMesh.
// "thesis N.N": a section of G. Balafas, Polyhedral Mesh Generation for CFD-Analysis of Complex
// Structures (Master's thesis, 2014; ../shared/reference/).
#include "core/Tolerances.hpp"
#include "mesh/PolyMesh.hpp"

#include <array>
#include <map>
#include <string>
#include <vector>

namespace pd::check
{

// ---------------------------------------------------------------------------------- topology

struct BoundaryDefinitionReport
{
    bool failed = false;
    std::string message;        // what is wrong with the first bad patch
    std::vector<label> patches; // patches whose start does not follow the previous one
};
// Patches contiguous from nInternalFaces to nFaces (polyBoundaryMesh::checkDefinition).
BoundaryDefinitionReport checkBoundaryDefinition(const PolyMesh& mesh);

struct IllegalCellsReport
{
    bool failed = false;
    std::vector<label> cells; // (<= nCells) cells with fewer than 4 faces
};
// Cells with <= 3 faces (checkTopology's "illegalCells").
IllegalCellsReport checkIllegalCells(const PolyMesh& mesh);

struct UnusedPointsReport
{
    bool failed = false;
    label nUnusedByFaces = 0;
    label nUnusedByCells = 0;
    std::vector<label> points;
};
// Points no face (or no cell) uses (primitiveMesh::checkPoints).
UnusedPointsReport checkUnusedPoints(const PolyMesh& mesh);

struct UpperTriangularReport
{
    bool failed = false;
    label nCellsWithMultipleFaces = 0; // cell pairs sharing more than one face (not an error)
    std::vector<label> faces;          // faces out of order, owner >= neighbour, or multiple
};
// Internal faces sorted by owner then neighbour, owner < neighbour (checkUpperTriangular).
UpperTriangularReport checkUpperTriangular(const PolyMesh& mesh);

struct FaceVerticesReport
{
    bool failed = false;
    label nErrors = 0;
    std::vector<label> faces; // faces with out-of-range or repeated vertex labels
};
// Face vertex labels in [0, nPoints) and not repeated in a face (checkFaceVertices).
FaceVerticesReport checkFaceVertices(const PolyMesh& mesh);

struct CellsZipUpReport
{
    bool failed = false;
    label nOpenCells = 0;     // cells with an edge only one of their faces uses
    std::vector<label> cells; // open cells and cells with an edge used by > 2 faces
};
// Every edge of a cell used by exactly two of its faces (checkCellsZipUp, -allTopology).
CellsZipUpReport checkCellsZipUp(const PolyMesh& mesh);

struct FaceFacesReport
{
    label nBaffleFaces = 0; // identical duplicate face pairs
    label nDuplicate = 0;   // faces with all points shared with a different-size face
    label nNonConsecutive =
        0; // faces whose shared points with a neighbour face are not consecutive
    std::vector<label> faces;
};
// Face-face connectivity (checkFaceFaces, -allTopology); checkMesh only warns.
FaceFacesReport checkFaceFaces(const PolyMesh& mesh);

struct RegionsReport
{
    label nRegions = 0;
    std::vector<label> cellRegion; // (nCells)
};
// Cells connected through internal faces (regionSplit); more than one region is a warning.
RegionsReport countRegions(const PolyMesh& mesh);

struct PatchTopology
{
    std::string name;
    label nFaces = 0;
    label nPoints = 0;
    std::string topology; // checkMesh's words: "ok (non-closed singly connected)", ...
    Vec3 boundMin, boundMax;
};
// Per patch: faces, points, surface topology and bounding box (checkTopology's patch table).
std::vector<PatchTopology> checkPatchTopology(const PolyMesh& mesh);

// ---------------------------------------------------------------------------------- geometry

struct BoundaryOpennessReport
{
    bool failed = false;
    Vec3 openness; // sum of boundary S_f / sum of |S_f|, per component
};
// The boundary closes (checkClosedBoundary, threshold 1e-6).
BoundaryOpennessReport checkBoundaryOpenness(const PolyMesh& mesh);

struct CellOpennessReport
{
    bool failed = false; // open cells or high aspect ratio
    double maxOpenness = 0;
    double maxAspectRatio = 0;
    std::vector<label> openCells;            // openness > 1e-6
    std::vector<label> highAspectRatioCells; // aspect ratio > 1000
    std::vector<double> openness;            // (nCells)
    std::vector<double> aspectRatio;         // (nCells)
};
// Each cell closes, and its aspect ratio (checkClosedCells, cellClosedness).
CellOpennessReport checkCellOpenness(const PolyMesh& mesh);

struct FaceAreasReport
{
    bool failed = false;
    double minArea = 0, maxArea = 0;
    std::vector<label> faces; // |S_f| < 1e-300
};
// Face area magnitudes positive (checkFaceAreas).
FaceAreasReport checkFaceAreas(const PolyMesh& mesh);

struct CellVolumesReport
{
    bool failed = false;
    double minVolume = 0, maxVolume = 0, totalVolume = 0;
    std::vector<label> cells; // V < 1e-300
};
// Cell volumes positive (checkCellVolumes).
CellVolumesReport checkCellVolumes(const PolyMesh& mesh);

struct NonOrthogonalityReport
{
    bool failed = false; // some face > 90 degrees
    double maxDegrees = 0, averageDegrees = 0;
    label nInternalFaces = 0;       // faces the statistics are over
    std::vector<label> severeFaces; // 70 < theta <= 90 degrees (a warning)
    std::vector<label> errorFaces;  // theta > 90 degrees
    std::vector<double> cosine;     // (nFaces) d.S/(|d||S|), 1 on boundary faces
};
// The cosine of an internal face's non-orthogonality, d.S / (|d||S|), guarded as OpenFOAM's
// (d: from the owner's centre to the neighbour's; S: the face's area vector). The one
// expression the checks, the repair's assessment and the point moves share, so their figures
// agree bit for bit.
inline double nonOrthogonalityCosine(const Vec3& d, const Vec3& S)
{
    return dot(d, S) / (mag(d) * mag(S) + ROOTVSMALL);
}

// Whether nonOrthogonalityCosine(d, S) is surely above `atLeast`, told from squares without a
// root: most faces are far from any threshold that matters, and need no figure. The margin
// (1e-5) covers the squares' rounding and the guard's share of |d||S| (below 1e-6 of it).
inline bool cosineSurelyAbove(const Vec3& d, const Vec3& S, double atLeast)
{
    const double c = dot(d, S);
    const double dS = magSqr(d) * magSqr(S);
    return c > 0 && dS > 1e-288 && c * c > atLeast * atLeast * dS * (1 + 1e-5);
}

// Non-orthogonality of internal faces (polyMesh::checkFaceOrthogonality).
NonOrthogonalityReport checkNonOrthogonality(const PolyMesh& mesh, double severeDegrees = 70);

struct WorstFace
{
    label face = NO_INDEX; // the internal face of highest non-orthogonality (lowest id of equals)
    double degrees = 0;
};
// The worst internal face by non-orthogonality (NO_INDEX without internal faces).
WorstFace worstNonOrthogonalFace(const PolyMesh& mesh);

struct SharedFacesBound
{
    std::vector<label> faces; // (ascending) the faces between the two cells, the one asked too
    double degrees = 0;       // the least worst non-orthogonality they can have
};
// The faces between internal face f's owner and neighbour, and the least non-orthogonality the
// worst of them can have wherever the two cells' centres are: the angular radius of the
// smallest cone round their area vectors (0 for one face, half their angle for two). Two
// pieces of one point's dual cell on either side of a crease of an interface meet on two or
// three planes; at a right-angled corner of three the bound is 54.74 deg, which no placement
// of the dual's points lowers.
SharedFacesBound sharedFacesBound(const PolyMesh& mesh, label f);

struct FacePyramidsReport
{
    bool failed = false;
    label nErrors = 0; // pyramids (owner or neighbour side) below -1e-15
    std::vector<label> faces;
};
// Face pyramids towards owner and neighbour centres positive (checkFacePyramids).
FacePyramidsReport checkFacePyramids(const PolyMesh& mesh, double minPyramidVolume = -SMALL);

struct SkewnessReport
{
    bool failed = false;
    double maxSkewness = 0;
    std::vector<label> faces;     // skewness > 4
    std::vector<double> skewness; // (nFaces)
};
// Face skewness, internal and boundary (polyMeshTools::faceSkewness).
SkewnessReport checkSkewness(const PolyMesh& mesh, double threshold = 4);
// The skewness of one face (the mesh's geometry must be built: not thread-safe otherwise).
double faceSkewness(const PolyMesh& mesh, label f);
// faceSkewness where it may be above `atMost`; elsewhere a value between it and `atMost` (its
// skewnessBound, or `atMost` where the squares show the bound below it): for a maximum over
// faces, or a test against a limit, that needs no walk.
double faceSkewnessAbove(const PolyMesh& mesh, label f, double atMost);
// skewness's first steps: |sv| over the normalisation's floor, a bound on the figure that its
// walk round the face's points can only lower (the normaliser only grows, the division is
// monotonic), bit for bit what skewness divides.
double skewnessBound(const Vec3& S, const Vec3& Cpf, const Vec3& d, double floorFactor);
// What skewnessBound takes the length of: the face centre's offset from the line between the
// cells' centres, where that line meets the face's plane.
inline Vec3 skewnessVector(const Vec3& S, const Vec3& Cpf, const Vec3& d)
{
    return Cpf - (dot(S, Cpf) / (dot(S, d) + ROOTVSMALL)) * d;
}
// Whether skewnessBound (its skewnessVector `sv`) is surely below `atMost`, from squares (the
// normaliser's guard only lowers the bound; the margin covers the rounding).
inline bool skewnessBoundSurelyBelow(const Vec3& sv, const Vec3& d, double floorFactor,
                                     double atMost)
{
    const double most = atMost * floorFactor;
    return atMost > 0 && magSqr(sv) * (1 + 1e-5) < most * most * magSqr(d);
}
// primitiveMeshTools::faceSkewness of the face (vertex loop, centre xf, area vector S) given
// Cpf (owner centre to face centre), d (owner to neighbour centre, or on the boundary to the
// owner's mirror image) and the normalisation floor (0.2 |d| inside, 0.4 |d| on the boundary).
double skewness(std::span<const label> face, const std::vector<Vec3>& points, const Vec3& xf,
                const Vec3& S, const Vec3& Cpf, const Vec3& d, double floorFactor);

struct FaceTetsReport
{
    bool failed = false;
    label nErrors = 0; // checkMesh's count (a face can count up to three times)
    std::vector<label> faces;
};
// Tet decomposition quality (polyMeshTetDecomposition::checkFaceTets, -allGeometry).
FaceTetsReport checkFaceTets(const PolyMesh& mesh, double minTetQuality = SMALL * SMALL);

struct EdgeLengthsReport
{
    bool failed = false;
    double minLength = 0, maxLength = 0;
    std::vector<label> points; // points on edges shorter than 1e-6 of the bounding box
};
// Shortest and longest face edges (checkEdgeLength, -allGeometry; checkMesh only warns).
EdgeLengthsReport checkEdgeLengths(const PolyMesh& mesh);

struct FaceAnglesReport
{
    bool failed = false;
    double maxConcaveDegrees = 0;
    std::vector<label> faces; // faces with a concave angle over 10 degrees
};
// Concave angles between consecutive face edges (checkFaceAngles, -allGeometry; a warning).
FaceAnglesReport checkFaceAngles(const PolyMesh& mesh, double maxDegrees = 10);

struct FaceFlatnessReport
{
    bool failed = false;
    double minFlatness = 1, averageFlatness = 1;
    label nSummed = 0;
    std::vector<label> faces; // flatness < 0.8
};
// |S_f| over the summed fan triangle areas (checkFaceFlatness, -allGeometry; a warning).
FaceFlatnessReport checkFaceFlatness(const PolyMesh& mesh, double warnFlatness = 0.8);

struct CellDeterminantReport
{
    bool failed = false;
    double minDeterminant = 0, averageDeterminant = 0;
    std::vector<label> cells; // determinant < 1e-3
};
// Determinant of the internal-face area tensor (polyMesh::checkCellDeterminant, -allGeometry).
CellDeterminantReport checkCellDeterminant(const PolyMesh& mesh);

struct ConcaveCellsReport
{
    bool failed = false;
    std::vector<label> cells;
};
// A face centre in front of another face's plane (checkConcaveCells, -allGeometry).
ConcaveCellsReport checkConcaveCells(const PolyMesh& mesh);

struct FaceWeightsReport
{
    bool failed = false;
    double minWeight = 1, averageWeight = 1;
    std::vector<label> faces; // weight < 0.05
};
// Interpolation weights of internal faces (polyMesh::checkFaceWeight, -allGeometry).
FaceWeightsReport checkFaceWeights(const PolyMesh& mesh, double minWeight = 0.05);

struct VolumeRatioReport
{
    bool failed = false;
    double minRatio = 1, averageRatio = 1;
    std::vector<label> faces; // ratio < 0.01
};
// Volume ratio of the two cells of each internal face (polyMesh::checkVolRatio, -allGeometry).
VolumeRatioReport checkVolumeRatio(const PolyMesh& mesh, double minRatio = 0.01);

// -------------------------------------------------------------------- polyhedral (not checkMesh)

struct StarShapedReport
{
    bool failed = false;
    double minTetVolumeRatio = 0; // min over tets of 6 V_tet / (6 V_cell / nTets), 1 ~ uniform
    std::vector<label> cells;     // cells with a tet of non-positive volume
};
// Star-shaped validity (thesis 4.2, Garimella): every tet (cell centre, face centre, edge) of
// every cell has positive volume.
StarShapedReport checkStarShaped(const PolyMesh& mesh);

struct FacePlanarityReport
{
    bool failed = false;
    double maxWarpDegrees = 0; // max angle between a fan triangle's normal and S_f
    std::vector<label> faces;  // faces warped more than the threshold
};
// Face planarity: the largest angle between a fan triangle (about x_f) and the face normal.
FacePlanarityReport checkFacePlanarity(const PolyMesh& mesh, double maxWarpDegrees = 30);

struct OrthogonalQualityReport
{
    bool failed = false;
    double minQuality = 1, averageQuality = 1;
    std::vector<label> cells;    // quality < threshold
    std::vector<double> quality; // (nCells)
};
// Fluent's orthogonal quality per cell: min over its faces of cos(S_f, C->x_f) and, for
// internal faces, cos(S_f, C->C_neighbour).
OrthogonalQualityReport checkOrthogonalQuality(const PolyMesh& mesh, double threshold = 0.01);

struct CellShapesReport
{
    label nHex = 0, nPrism = 0, nWedge = 0, nPyramid = 0, nTetWedge = 0, nTet = 0, nPolyhedra = 0;
    std::map<label, label> polyhedraByFaces; // faces per cell -> cells, polyhedra only
    std::map<label, label> cellsByFaces;     // faces per cell -> cells, every cell
};
// Cell types as checkMesh counts them, and the histogram of faces per cell.
CellShapesReport cellShapeStatistics(const PolyMesh& mesh);

// Tet quality as OpenFOAM's tetrahedron::quality(): signed volume over that of the regular tet
// with the same circumradius.
double tetQuality(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);

// Cell faces in OpenFOAM's order (primitiveMesh::calcCells): owned faces ascending, then the
// faces it neighbours ascending. Some checks report different ids in another order.
labelCompactList openFoamCellFaces(const PolyMesh& mesh);

} // namespace pd::check
