#include "io/foamMesh.hpp"

#include <cmath>

#include "io/TextCursor.hpp"

#include <algorithm>
#include <filesystem>
#include <map>

namespace pd
{

namespace fs = std::filesystem;

namespace
{

// One OpenFOAM file in memory with its parsed FoamFile header.
class FoamFile
{
  public:
    explicit FoamFile(const std::string& path)
        : bytes_(readFileBytes(path)), in_(path, bytes_.data(), bytes_.data() + bytes_.size())
    {
        in_.skipSpaceAndComments();
        if (in_.token() != "FoamFile") in_.fail("expected a FoamFile header");
        in_.expectChar('{');
        for (;;)
        {
            in_.skipSpaceAndComments();
            if (in_.peekChar('}'))
            {
                in_.advance();
                break;
            }
            const std::string key(wordToken());
            std::string value;
            in_.skipSpace();
            while (in_.peek() != ';' && in_.peek() != '\0' && in_.peek() != '\n')
                value.push_back(in_.peek()), in_.advance();
            if (in_.peek() != ';') in_.fail("expected ';' after FoamFile entry '" + key + "'");
            in_.advance();
            while (!value.empty() && value.back() == ' ') value.pop_back();
            if (value.size() >= 2 && value.front() == '"')
                value = value.substr(1, value.size() - 2);
            header_[key] = value;
        }
        const std::string format = header_["format"];
        if (format != "ascii" && format != "binary")
            in_.fail("expected format ascii or binary in the FoamFile header");
        binary_ = format == "binary";
        const std::string arch = header_.count("arch") ? header_["arch"] : "";
        if (arch.find("label=64") != std::string::npos) labelBytes_ = 8;
        if (arch.find("scalar=32") != std::string::npos) scalarBytes_ = 4;
        if (arch.find("MSB") != std::string::npos)
            in_.fail("big-endian (MSB) binary files are not supported");
    }

    TextCursor& in() { return in_; }
    bool binary() const { return binary_; }
    std::string headerValue(const std::string& key) const
    {
        auto it = header_.find(key);
        return it == header_.end() ? "" : it->second;
    }

    std::string_view wordToken()
    {
        in_.skipSpaceAndComments();
        const char* start = in_.position();
        while (in_.peek() != '\0' && !TextCursor::isSpace(in_.peek()) &&
               !TextCursor::isDelimiter(in_.peek()))
            in_.advance();
        return {start, static_cast<std::size_t>(in_.position() - start)};
    }

    long listSize(const char* what)
    {
        in_.skipSpaceAndComments();
        const long n = in_.integer<long>(what);
        if (n < 0) in_.fail(std::string("expected a non-negative size of ") + what);
        return n;
    }

    // A list of labels: ASCII "N(a b c)", uniform "N{a}", or binary "N(<bytes>)".
    template <class Labels = std::vector<label>> Labels labelList(const char* what)
    {
        const long n = listSize(what);
        in_.skipSpaceAndComments();
        const bool uniform = in_.peek() == '{';
        if (uniform && n > labelMax)
            in_.fail(std::string("list of ") + what + " too long for 32-bit labels");
        if (!uniform)
            in_.checkCount(static_cast<std::uint64_t>(n), binary_ ? labelBytes_ : 2, what);
        Labels result(n);
        if (uniform)
        {
            in_.advance();
            const long v = in_.integer<long>(what);
            in_.expectChar('}');
            std::fill(result.begin(), result.end(), static_cast<label>(v));
            return result;
        }
        if (binary_ && n == 0 && in_.peek() != '(') return result;
        in_.expectChar('(');
        if (binary_)
        {
            const char* p = in_.binary(static_cast<std::size_t>(n) * labelBytes_, what);
            if (labelBytes_ == 4)
            {
                if (n > 0) std::memcpy(result.data(), p, n * 4); // data() may be null when empty
            }
            else
                for (long i = 0; i < n; ++i)
                {
                    std::int64_t v;
                    std::memcpy(&v, p + 8 * i, 8);
                    result[i] = static_cast<label>(v);
                }
        }
        else
            for (long i = 0; i < n; ++i) result[i] = in_.integer<label>(what);
        in_.expectChar(')');
        return result;
    }

    std::vector<Vec3> vectorList(const char* what)
    {
        const long n = listSize(what);
        in_.skipSpaceAndComments();
        in_.checkCount(static_cast<std::uint64_t>(n), binary_ ? 3 * scalarBytes_ : 8, what);
        std::vector<Vec3> result(n);
        if (binary_ && n == 0 && in_.peek() != '(') return result;
        in_.expectChar('(');
        if (binary_)
        {
            const char* p = in_.binary(static_cast<std::size_t>(n) * 3 * scalarBytes_, what);
            for (long i = 0; i < n; ++i)
                for (int k = 0; k < 3; ++k)
                {
                    if (scalarBytes_ == 8)
                    {
                        double v;
                        std::memcpy(&v, p + (3 * i + k) * 8, 8);
                        result[i][k] = v;
                    }
                    else
                    {
                        float v;
                        std::memcpy(&v, p + (3 * i + k) * 4, 4);
                        result[i][k] = v;
                    }
                    if (!std::isfinite(result[i][k]))
                        in_.fail(std::string("expected ") + what +
                                 " (finite numbers), found a non-finite value in entry " +
                                 std::to_string(i) + " of the binary list");
                }
        }
        else
            for (long i = 0; i < n; ++i)
            {
                in_.expectChar('(');
                result[i].x = in_.real(what);
                result[i].y = in_.real(what);
                result[i].z = in_.real(what);
                in_.expectChar(')');
            }
        in_.expectChar(')');
        return result;
    }

  private:
    FileBytes bytes_;
    TextCursor in_;
    std::map<std::string, std::string> header_;
    bool binary_ = false;
    std::size_t labelBytes_ = 4;
    std::size_t scalarBytes_ = 8;
};

std::string findFile(const fs::path& dir, const std::string& name, bool required)
{
    // OpenFOAM's rule: the plain file wins over its .gz twin.
    if (fs::exists(dir / name)) return (dir / name).string();
    if (fs::exists(dir / (name + ".gz"))) return (dir / (name + ".gz")).string();
    if (required)
        throw InputError((dir / name).string(), 0,
                         "missing polyMesh file (expected " + name + " or " + name + ".gz)");
    return "";
}

labelCompactList readFaces(const std::string& path)
{
    FoamFile file(path);
    TextCursor& in = file.in();
    const std::string cls = file.headerValue("class");
    labelCompactList faces;
    if (cls == "faceCompactList")
    {
        faces.offsets = file.labelList<RawVector<label>>("face offsets");
        faces.values = file.labelList<RawVector<label>>("face vertices");
        if (faces.offsets.empty()) faces.offsets.push_back(0);
        if (faces.offsets.front() != 0 ||
            static_cast<std::size_t>(faces.offsets.back()) != faces.values.size())
            in.fail("inconsistent faceCompactList: offsets do not match the vertex list");
        for (std::size_t i = 1; i < faces.offsets.size(); ++i)
            if (faces.offsets[i] < faces.offsets[i - 1])
                in.fail("decreasing offsets in faceCompactList");
        return faces;
    }
    if (cls != "faceList")
        in.fail("expected class faceList or faceCompactList, found '" + cls + "'");
    const long n = file.listSize("number of faces");
    in.checkCount(static_cast<std::uint64_t>(n), 3, "faces");
    faces.offsets.reserve(n + 1);
    faces.values.reserve(static_cast<std::size_t>(n) * 4);
    in.expectChar('(');
    for (long f = 0; f < n; ++f)
    {
        const long k = in.integer<long>("face vertex count");
        if (k < 0 || k > 1'000'000) in.fail("expected a face vertex count");
        in.expectChar('(');
        for (long i = 0; i < k; ++i) faces.values.push_back(in.integer<label>("face vertex label"));
        in.expectChar(')');
        faces.offsets.push_back(static_cast<label>(faces.values.size()));
    }
    in.expectChar(')');
    return faces;
}

// Skips one dictionary value up to its ';' (words, numbers, lists, nested parentheses).
std::vector<std::string> valueTokens(FoamFile& file)
{
    TextCursor& in = file.in();
    std::vector<std::string> tokens;
    int depth = 0;
    for (;;)
    {
        in.skipSpaceAndComments();
        const char c = in.peek();
        if (c == '\0') in.fail("expected ';' ending a dictionary entry, found end of file");
        if (c == ';' && depth == 0)
        {
            in.advance();
            return tokens;
        }
        if (c == '(' || c == ')' || c == ';' || c == '{' || c == '}')
        {
            depth += c == '(' ? 1 : (c == ')' ? -1 : 0);
            tokens.emplace_back(1, c);
            in.advance();
            continue;
        }
        tokens.emplace_back(file.wordToken());
        if (tokens.back().empty()) in.fail("unexpected character in dictionary");
    }
}

std::vector<Patch> readBoundary(const std::string& path)
{
    FoamFile file(path);
    TextCursor& in = file.in();
    const long n = file.listSize("number of patches");
    in.expectChar('(');
    std::vector<Patch> patches;
    for (long i = 0; i < n; ++i)
    {
        Patch p;
        p.name = std::string(file.wordToken());
        if (p.name.empty()) in.fail("expected a patch name");
        in.expectChar('{');
        bool haveType = false, haveSize = false, haveStart = false;
        for (;;)
        {
            in.skipSpaceAndComments();
            if (in.peek() == '}')
            {
                in.advance();
                break;
            }
            const std::string key(file.wordToken());
            if (key.empty()) in.fail("expected a patch entry or '}'");
            if (key == "nFaces")
            {
                p.size = in.integer<label>("nFaces");
                in.expectChar(';');
                haveSize = true;
            }
            else if (key == "startFace")
            {
                p.start = in.integer<label>("startFace");
                in.expectChar(';');
                haveStart = true;
            }
            else
            {
                auto tokens = valueTokens(file);
                if (key == "type" && !tokens.empty())
                {
                    p.type = tokens[0];
                    haveType = true;
                }
                if (key == "inGroups")
                    for (const auto& t : tokens)
                        if (t != "(" && t != ")" && t.find("List<") != 0 &&
                            !(t[0] >= '0' && t[0] <= '9'))
                            p.inGroups.push_back(t);
            }
        }
        if (!haveType || !haveSize || !haveStart)
            in.fail("patch '" + p.name + "' needs type, nFaces and startFace");
        patches.push_back(std::move(p));
    }
    in.expectChar(')');
    return patches;
}

std::vector<Zone> readZones(const std::string& path, const char* labelsKey)
{
    FoamFile file(path);
    TextCursor& in = file.in();
    const long n = file.listSize("number of zones");
    in.expectChar('(');
    std::vector<Zone> zones;
    for (long i = 0; i < n; ++i)
    {
        Zone z;
        z.name = std::string(file.wordToken());
        in.expectChar('{');
        for (;;)
        {
            in.skipSpaceAndComments();
            if (in.peek() == '}')
            {
                in.advance();
                break;
            }
            const std::string key(file.wordToken());
            if (key == labelsKey || key == "flipMap")
            {
                in.skipSpaceAndComments();
                if (in.peek() == 'L') file.wordToken(); // List<label> / List<bool>
                std::vector<label> values = file.labelList(key.c_str());
                in.expectChar(';');
                if (key == labelsKey)
                    z.labels = std::move(values);
                else
                    for (const label v : values) z.flipMap.push_back(v != 0);
            }
            else
                valueTokens(file);
        }
        zones.push_back(std::move(z));
    }
    in.expectChar(')');
    return zones;
}

} // namespace

std::string foamMeshDirectory(const std::string& path)
{
    const fs::path p(path);
    for (const fs::path& dir : {p / "constant" / "polyMesh", p})
        if (fs::is_directory(dir) && (fs::exists(dir / "faces") || fs::exists(dir / "faces.gz")))
            return dir.string();
    return "";
}

PolyMesh readFoamMesh(const std::string& path)
{
    const std::string dirName = foamMeshDirectory(path);
    if (dirName.empty())
        throw InputError(path, 0,
                         "not an OpenFOAM case: expected constant/polyMesh/faces (or faces.gz)");
    const fs::path dir(dirName);
    PolyMesh mesh;
    {
        FoamFile file(findFile(dir, "points", true));
        mesh.points = file.vectorList("points");
    }
    mesh.faces = readFaces(findFile(dir, "faces", true));
    {
        FoamFile file(findFile(dir, "owner", true));
        mesh.owner = file.labelList("owner");
    }
    {
        FoamFile file(findFile(dir, "neighbour", true));
        mesh.neighbour = file.labelList("neighbour");
    }
    mesh.patches = readBoundary(findFile(dir, "boundary", true));
    if (auto z = findFile(dir, "cellZones", false); !z.empty())
        mesh.cellZones = readZones(z, "cellLabels");
    if (auto z = findFile(dir, "faceZones", false); !z.empty())
        mesh.faceZones = readZones(z, "faceLabels");

    // Old-style neighbour lists have one entry per face, -1 on the boundary.
    while (!mesh.neighbour.empty() && mesh.neighbour.back() == -1 &&
           mesh.neighbour.size() == mesh.owner.size())
    {
        const auto firstBoundary = std::find(mesh.neighbour.begin(), mesh.neighbour.end(), -1);
        mesh.neighbour.erase(firstBoundary, mesh.neighbour.end());
    }
    // Consistency, so later stages can index without checks.
    const std::string facesFile = (dir / "faces").string();
    if (static_cast<label>(mesh.owner.size()) != mesh.nFaces())
        throw InputError((dir / "owner").string(), 0,
                         "expected " + std::to_string(mesh.nFaces()) +
                             " owners (one per face), found " + std::to_string(mesh.owner.size()));
    if (mesh.neighbour.size() > mesh.owner.size())
        throw InputError((dir / "neighbour").string(), 0, "more neighbours than faces");
    for (label v : mesh.faces.values)
        if (v < 0 || v >= mesh.nPoints())
            throw InputError(facesFile, 0,
                             "face vertex " + std::to_string(v) + " out of range (nPoints " +
                                 std::to_string(mesh.nPoints()) + ")");
    // A cell has at least 4 faces and each face at most 2 cells, so a valid cell label is
    // below nFaces; a larger one is corrupt (and would make every per-cell array huge).
    for (std::size_t f = 0; f < mesh.owner.size(); ++f)
        if (mesh.owner[f] < 0 || mesh.owner[f] >= mesh.nFaces())
            throw InputError((dir / "owner").string(), 0,
                             "owner of face " + std::to_string(f) + " is cell " +
                                 std::to_string(mesh.owner[f]) + ": expected a cell label in 0.." +
                                 std::to_string(mesh.nFaces() - 1));
    for (std::size_t f = 0; f < mesh.neighbour.size(); ++f)
        if (mesh.neighbour[f] < 0 || mesh.neighbour[f] >= mesh.nFaces())
            throw InputError((dir / "neighbour").string(), 0,
                             "neighbour of face " + std::to_string(f) + " is cell " +
                                 std::to_string(mesh.neighbour[f]) +
                                 ": expected a cell label in 0.." +
                                 std::to_string(mesh.nFaces() - 1));
    return mesh;
}

} // namespace pd
