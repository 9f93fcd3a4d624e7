#include "io/readGmsh.hpp"

#include "core/Threads.hpp"
#include "io/TextCursor.hpp"
#include "io/foamWord.hpp"

#include "core/Mask.hpp"
#include "core/RawVector.hpp"
#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <omp.h>
#include <optional>
#include <string_view>
#include <unordered_map>
#include <vector>

namespace pd
{

namespace
{

// Gmsh element types: node count, dimension, corner count and the shape they map to.
struct ElementType
{
    int nodes = 0;
    int dim = -1;
    int corners = 0;
    bool higherOrder = false;
    std::optional<CellShape> shape;
};

ElementType elementType(int type)
{
    switch (type)
    {
    case 15:
        return {1, 0, 1, false, {}};
    case 1:
        return {2, 1, 2, false, {}};
    case 8:
        return {3, 1, 2, true, {}};
    case 26:
        return {4, 1, 2, true, {}};
    case 27:
        return {5, 1, 2, true, {}};
    case 28:
        return {6, 1, 2, true, {}};
    case 2:
        return {3, 2, 3, false, {}};
    case 9:
        return {6, 2, 3, true, {}};
    case 20:
        return {9, 2, 3, true, {}};
    case 21:
        return {10, 2, 3, true, {}};
    case 22:
        return {12, 2, 3, true, {}};
    case 23:
        return {15, 2, 3, true, {}};
    case 3:
        return {4, 2, 4, false, {}};
    case 16:
        return {8, 2, 4, true, {}};
    case 10:
        return {9, 2, 4, true, {}};
    case 4:
        return {4, 3, 4, false, CellShape::tet};
    case 11:
        return {10, 3, 4, true, CellShape::tet};
    case 29:
        return {20, 3, 4, true, CellShape::tet};
    case 30:
        return {35, 3, 4, true, CellShape::tet};
    case 31:
        return {56, 3, 4, true, CellShape::tet};
    case 5:
        return {8, 3, 8, false, CellShape::hex};
    case 17:
        return {20, 3, 8, true, CellShape::hex};
    case 12:
        return {27, 3, 8, true, CellShape::hex};
    case 92:
        return {64, 3, 8, true, CellShape::hex};
    case 6:
        return {6, 3, 6, false, CellShape::prism};
    case 18:
        return {15, 3, 6, true, CellShape::prism};
    case 13:
        return {18, 3, 6, true, CellShape::prism};
    case 7:
        return {5, 3, 5, false, CellShape::pyramid};
    case 19:
        return {13, 3, 5, true, CellShape::pyramid};
    case 14:
        return {14, 3, 5, true, CellShape::pyramid};
    default:
        return {};
    }
}

// The fast path for the big line-structured sections of ASCII files ($Nodes and $Elements of
// msh 2.2): the section is cut at line boundaries into one chunk per thread and each chunk is
// scanned strictly (unsigned integers and reals separated by blanks, one record per line).
// Anything unusual makes the scan give up, and the caller then re-reads the section with the
// general serial TextCursor parser, which reports errors with their line; so the fast path
// needs no error messages and accepts exactly what the serial parser accepts for such files.
class LineScanner
{
  public:
    LineScanner(const char* begin, const char* end) : p_(begin), end_(end) {}
    bool atEnd() const { return p_ >= end_; }
    const char* position() const { return p_; }

    bool unsignedInt(std::uint64_t& value)
    {
        skipBlanks();
        const char* start = p_;
        std::uint64_t v = 0;
        while (p_ < end_ && static_cast<unsigned>(*p_ - '0') < 10 && p_ - start < 18)
            v = 10 * v + static_cast<unsigned>(*p_++ - '0');
        value = v;
        return p_ > start && fieldEnds();
    }
    bool real(double& value)
    {
        skipBlanks();
        const char* start = (p_ < end_ && *p_ == '+') ? p_ + 1 : p_;
        auto [ptr, ec] = std::from_chars(start, end_, value);
        if (ec != std::errc()) return false;
        p_ = ptr;
        return fieldEnds();
    }
    // Moves past the next newline, whatever comes before it.
    void skipLine()
    {
        const void* nl = std::memchr(p_, '\n', static_cast<std::size_t>(end_ - p_));
        p_ = nl ? static_cast<const char*>(nl) + 1 : end_;
    }
    // The line ends here (trailing blanks allowed); moves past its newline.
    bool endLine()
    {
        while (p_ < end_ && (*p_ == ' ' || *p_ == '\t' || *p_ == '\r')) ++p_;
        if (p_ < end_ && *p_ != '\n') return false;
        if (p_ < end_) ++p_;
        return true;
    }

  private:
    void skipBlanks()
    {
        while (p_ < end_ && (*p_ == ' ' || *p_ == '\t')) ++p_;
    }
    bool fieldEnds() const
    {
        return p_ >= end_ || *p_ == ' ' || *p_ == '\t' || *p_ == '\r' || *p_ == '\n';
    }

    const char* p_;
    const char* end_;
};

// The first `tag` (a section's end tag) in [begin, end), or nullptr: the threads search one
// 1 MB window each, round after round, so that the first read of a big section's bytes (from
// memory, not yet in any cache: 5 ms for the 11 MB of a 300k-tet file's elements) is shared.
const char* findTag(const char* begin, const char* end, std::string_view tag)
{
    auto findIn = [&](const char* from, const char* to) -> const char*
    {
        const std::string_view text(from, static_cast<std::size_t>(to - from));
        const std::size_t at = text.find(tag);
        return at == std::string_view::npos ? nullptr : from + at;
    };
    constexpr std::size_t window = std::size_t{1} << 20;
    const int nThreads = std::max(1, omp_get_max_threads());
    const auto length = static_cast<std::size_t>(end - begin);
    if (nThreads == 1 || length < 2 * window) return findIn(begin, end);
    // The first window alone: most sections end in it, and a round of windows finds a tag in
    // its first no sooner than one thread does.
    if (const char* at = findIn(begin, begin + window + tag.size() - 1)) return at;
    const std::size_t round = window * static_cast<std::size_t>(nThreads);
    std::vector<const char*> found(static_cast<std::size_t>(nThreads));
    for (std::size_t first = window; first < length; first += round)
    {
#pragma omp parallel for schedule(static, 1)
        for (int t = 0; t < nThreads; ++t)
        {
            const std::size_t from = first + static_cast<std::size_t>(t) * window;
            // Windows overlap by the tag's length less one: a tag across a seam is found.
            found[static_cast<std::size_t>(t)] =
                from < length
                    ? findIn(begin + from, begin + std::min(length, from + window + tag.size() - 1))
                    : nullptr;
        }
        for (const char* at : found)
            if (at) return at;
    }
    return nullptr;
}

// The lines of [begin, end) cut into about `parts` chunks at line starts.
std::vector<const char*> splitLines(const char* begin, const char* end, int parts)
{
    std::vector<const char*> cuts{begin};
    const std::size_t length = static_cast<std::size_t>(end - begin);
    for (int k = 1; k < parts; ++k)
    {
        const char* c =
            begin + length * static_cast<std::size_t>(k) / static_cast<std::size_t>(parts);
        c = std::max(c, cuts.back());
        const void* nl = std::memchr(c, '\n', static_cast<std::size_t>(end - c));
        c = nl ? static_cast<const char*>(nl) + 1 : end;
        if (c > cuts.back() && c < end) cuts.push_back(c);
    }
    cuts.push_back(end);
    return cuts;
}

int chunkCount(std::size_t bytes)
{
    // Below a megabyte (a few ms of parsing) the threads cost more than they save.
    return bytes < (std::size_t{1} << 20) ? 1 : std::max(1, omp_get_max_threads());
}

// Node tag -> node index: a dense table while the tags are reasonably compact (the usual
// case: one load per lookup), a hash map above that, so that a few nodes with huge tags (msh
// allows gaps) cannot make the table huge.
class NodeTagMap
{
  public:
    void reset(std::size_t expectedNodes, std::size_t maxTag)
    {
        sparse_.clear();
        limit_ = 8 * expectedNodes + (std::size_t{1} << 20);
        dense_.assign(std::min(maxTag, limit_ - 1) + 1, NO_INDEX);
    }
    label find(std::uint64_t tag) const
    {
        if (tag < dense_.size()) return dense_[tag];
        if (tag < limit_ || sparse_.empty()) return NO_INDEX;
        const auto it = sparse_.find(tag);
        return it == sparse_.end() ? NO_INDEX : it->second;
    }
    // False if the tag is already there.
    bool insert(std::uint64_t tag, label index)
    {
        if (tag >= limit_) return sparse_.emplace(tag, index).second;
        if (tag >= dense_.size())
            dense_.resize(
                std::min<std::size_t>(std::max<std::size_t>(tag + 1, 2 * dense_.size()), limit_),
                NO_INDEX);
        if (dense_[tag] != NO_INDEX) return false;
        dense_[tag] = index;
        return true;
    }
    // The dense table, complete when nothing went to the hash map (the fast element parser).
    const std::vector<label>& dense() const { return dense_; }
    bool denseOnly() const { return sparse_.empty(); }

  private:
    std::vector<label> dense_;
    std::unordered_map<std::uint64_t, label> sparse_;
    std::size_t limit_ = std::size_t{1} << 20;
};

class GmshReader
{
  public:
    GmshReader(const std::string& path, FileBytes&& bytes, GmshInfo& info)
        : path_(path), bytes_(std::move(bytes)),
          in_(path, bytes_.data(), bytes_.data() + bytes_.size()), info_(info)
    {
    }

    ShapeMesh read()
    {
        bool haveFormat = false, haveNodes = false, haveElements = false;
        while (!in_.atEnd())
        {
            const long line = in_.line();
            const std::string_view section = in_.token();
            if (section.empty()) break;
            if (section.front() != '$' || section.starts_with("$End"))
                in_.fail("expected a section header such as $Nodes, found '" +
                         std::string(section.substr(0, 40)) + "'");
            // Section headers end their line; binary data starts right after the newline.
            in_.skipLine();
            if (section == "$MeshFormat")
            {
                readFormat();
                haveFormat = true;
            }
            else if (!haveFormat)
                throw InputError(path_, line,
                                 "expected $MeshFormat as the first section, found '" +
                                     std::string(section) + "'");
            else if (section == "$PhysicalNames")
                readPhysicalNames();
            else if (section == "$Entities")
                readEntities();
            else if (section == "$Nodes")
            {
                if (info_.version < 4)
                    readNodes2();
                else
                    readNodes4();
                haveNodes = true;
            }
            else if (section == "$Elements")
            {
                if (!haveNodes)
                    throw InputError(path_, line, "$Elements before $Nodes: expected $Nodes first");
                if (info_.version < 4)
                    readElements2();
                else
                    readElements4();
                haveElements = true;
            }
            else
                skipSection(std::string(section.substr(1)), line);
        }
        if (!haveFormat) in_.fail("expected $MeshFormat, the file is empty or not a Gmsh mesh");
        if (!haveNodes) in_.fail("expected a $Nodes section, found end of file");
        if (!haveElements) in_.fail("expected an $Elements section, found end of file");
        return finish();
    }

  private:
    // ---- sections shared by both versions ----
    void readFormat()
    {
        const std::string_view v = in_.token();
        if (v == "2.2" || v == "2.1" || v == "2")
            info_.version = 2.2;
        else if (v == "4.1")
            info_.version = 4.1;
        else if (v == "4" || v == "4.0")
            in_.fail(
                "msh format 4.0 is not supported: expected 2.2 or 4.1 (re-save with Gmsh >= 4.1)");
        else
            in_.fail("expected msh version 2.2 or 4.1, found '" + std::string(v) + "'");
        const int fileType = in_.integer<int>("file type (0 = ASCII, 1 = binary)");
        const int dataSize = in_.integer<int>("data size");
        if (fileType != 0 && fileType != 1) in_.fail("expected file type 0 or 1");
        if (dataSize != 8) in_.fail("expected data size 8 (double precision)");
        info_.binary = fileType == 1;
        in_.skipLine();
        if (info_.binary)
        {
            const int one = in_.binaryValue<int>("endianness marker");
            if (one != 1) in_.fail("binary file with foreign byte order: expected little-endian");
            in_.skipLine();
        }
        in_.expect("$EndMeshFormat");
    }

    void readPhysicalNames()
    {
        const long n = in_.integer<long>("number of physical names");
        if (n < 0) in_.fail("expected a non-negative number of physical names");
        in_.checkCount(static_cast<std::uint64_t>(n), 6, "physical names");
        for (long i = 0; i < n; ++i)
        {
            const int dim = in_.integer<int>("physical dimension");
            const int tag = in_.integer<int>("physical tag");
            in_.skipSpace();
            std::string_view rest = in_.restOfLine();
            const auto q0 = rest.find('"');
            const auto q1 = rest.rfind('"');
            if (q0 == std::string_view::npos || q1 == q0)
                in_.fail("expected a quoted physical name");
            physicalNames_[{dim, tag}] = std::string(rest.substr(q0 + 1, q1 - q0 - 1));
        }
        in_.expect("$EndPhysicalNames");
    }

    void skipSection(const std::string& name, long startLine)
    {
        const std::string endTag = "$End" + name;
        const char* at = findTag(in_.position(), in_.end(), endTag);
        if (!at) throw InputError(path_, startLine, "section $" + name + " has no " + endTag);
        in_.seek(at + endTag.size());
    }

    // ---- nodes ----
    void addNode(std::size_t tag, const Vec3& x)
    {
        if (tag == 0 || tag > 2'000'000'000)
            in_.fail("node tag " + std::to_string(tag) + " out of range");
        if (!std::isfinite(x.x) || !std::isfinite(x.y) || !std::isfinite(x.z))
            in_.fail("node " + std::to_string(tag) +
                     " has a coordinate that is not a finite number");
        if (points_.size() >= static_cast<std::size_t>(labelMax))
            in_.fail("too many nodes for 32-bit labels");
        if (!tagToNode_.insert(tag, static_cast<label>(points_.size())))
            in_.fail("node " + std::to_string(tag) + " defined twice");
        points_.push_back(x);
    }

    void readNodes2()
    {
        const long n = in_.integer<long>("number of nodes");
        if (n < 0) in_.fail("expected a non-negative number of nodes");
        in_.checkCount(static_cast<std::uint64_t>(n), info_.binary ? 28 : 8, "nodes");
        points_.reserve(n);
        tagToNode_.reset(static_cast<std::size_t>(n), static_cast<std::size_t>(n));
        if (info_.binary)
        {
            in_.skipLine();
            const char* p =
                in_.binary(static_cast<std::size_t>(n) * (4 + 24), "node data ($Nodes)");
            for (long i = 0; i < n; ++i, p += 28)
            {
                int tag;
                double x[3];
                std::memcpy(&tag, p, 4);
                std::memcpy(x, p + 4, 24);
                addNode(static_cast<std::size_t>(tag), {x[0], x[1], x[2]});
            }
        }
        else if (!fastNodes2(n))
        {
            for (long i = 0; i < n; ++i)
            {
                const long tag = in_.integer<long>("node number");
                const double x = in_.real("node x coordinate");
                const double y = in_.real("node y coordinate");
                const double z = in_.real("node z coordinate");
                addNode(static_cast<std::size_t>(tag), {x, y, z});
            }
        }
        in_.expect("$EndNodes", "after the node list");
        info_.nodesRead = static_cast<label>(points_.size());
    }

    template <class T> T value(bool binary, const char* what)
    {
        if (binary) return in_.binaryValue<T>(what);
        return in_.integer<T>(what);
    }

    void readNodes4()
    {
        const bool bin = info_.binary;
        const std::size_t nBlocks = value<std::size_t>(bin, "number of node blocks");
        const std::size_t nNodes = value<std::size_t>(bin, "number of nodes");
        value<std::size_t>(bin, "minimum node tag");
        const std::size_t maxTag = value<std::size_t>(bin, "maximum node tag");
        if (maxTag > 2'000'000'000) in_.fail("node tags too large");
        in_.checkCount(nBlocks, bin ? 24 : 8, "node blocks");
        in_.checkCount(nNodes, bin ? 32 : 8, "nodes");
        points_.reserve(nNodes);
        tagToNode_.reset(nNodes, maxTag);
        std::vector<std::size_t> tags;
        for (std::size_t b = 0; b < nBlocks; ++b)
        {
            const int entityDim = value<int>(bin, "entity dimension");
            value<int>(bin, "entity tag");
            const int parametric = value<int>(bin, "parametric flag");
            const std::size_t n = value<std::size_t>(bin, "number of nodes in block");
            if (n > nNodes) in_.fail("node block larger than the node count");
            tags.resize(n);
            const int nParametric = parametric ? entityDim : 0; // u (curves), u v (surfaces)
            if (bin)
            {
                const char* p = in_.binary(n * sizeof(std::size_t), "node tags");
                if (n > 0)
                    std::memcpy(tags.data(), p,
                                n * sizeof(std::size_t)); // data() may be null when empty
                if (parametric)
                    in_.fail("parametric node blocks are not supported in binary files");
                const char* xyz = in_.binary(n * 24, "node coordinates");
                for (std::size_t i = 0; i < n; ++i)
                {
                    double x[3];
                    std::memcpy(x, xyz + 24 * i, 24);
                    addNode(tags[i], {x[0], x[1], x[2]});
                }
            }
            else
            {
                for (std::size_t i = 0; i < n; ++i) tags[i] = in_.integer<std::size_t>("node tag");
                for (std::size_t i = 0; i < n; ++i)
                {
                    const double x = in_.real("node x coordinate");
                    const double y = in_.real("node y coordinate");
                    const double z = in_.real("node z coordinate");
                    for (int k = 0; k < nParametric; ++k) in_.real("parametric coordinate");
                    addNode(tags[i], {x, y, z});
                }
            }
        }
        in_.expect("$EndNodes", "after the node blocks");
        info_.nodesRead = static_cast<label>(points_.size());
    }

    // ---- entities (4.1) ----
    void readEntities()
    {
        const bool bin = info_.binary;
        std::size_t count[4];
        for (auto& c : count)
        {
            c = value<std::size_t>(bin, "number of entities");
            in_.checkCount(c, bin ? 40 : 10, "entities");
        }
        for (int dim = 0; dim < 4; ++dim)
        {
            for (std::size_t i = 0; i < count[dim]; ++i)
            {
                const int tag = value<int>(bin, "entity tag");
                const int nReal = dim == 0 ? 3 : 6;
                for (int k = 0; k < nReal; ++k)
                {
                    if (bin)
                        in_.binaryValue<double>("entity bounding box");
                    else
                        in_.real("entity bounding box");
                }
                const std::size_t nPhysical = value<std::size_t>(bin, "number of physical tags");
                int firstPhysical = 0;
                for (std::size_t k = 0; k < nPhysical; ++k)
                {
                    const int ph = value<int>(bin, "physical tag");
                    if (k == 0) firstPhysical = ph;
                }
                if (nPhysical > 0) entityPhysical_[{dim, tag}] = firstPhysical;
                if (nPhysical > 0 && (dim == 2 || dim == 3)) anyPhysical_ = true;
                if (dim > 0)
                {
                    const std::size_t nBounding =
                        value<std::size_t>(bin, "number of bounding entities");
                    for (std::size_t k = 0; k < nBounding; ++k)
                        value<int>(bin, "bounding entity tag");
                }
            }
        }
        in_.expect("$EndEntities");
    }

    // ---- elements ----
    label node(std::size_t tag, std::size_t elementTag)
    {
        const label index = tagToNode_.find(tag);
        if (index == NO_INDEX)
            in_.fail("element " + std::to_string(elementTag) + " references node " +
                     std::to_string(tag) + ", which is not in $Nodes");
        return index;
    }

    void addElement(int type, std::size_t elementTag, int physical, int entity, const label* nodes)
    {
        const ElementType et = elementType(type);
        if (et.dim < 0)
            in_.fail("unsupported element type " + std::to_string(type) + " (element " +
                     std::to_string(elementTag) + ")");
        if (et.dim < 2) return;
        if (et.higherOrder) ++info_.higherOrderElements;
        if (et.dim == 3)
        {
            cellShape_.push_back(*et.shape);
            addCellTag(elementTag);
            cellVertices_.appendRow(nodes, nodes + et.corners);
            cellPhysical_.push_back(physical);
            cellEntity_.push_back(entity);
        }
        else
        {
            boundaryFaces_.appendRow(nodes, nodes + et.corners);
            boundaryPhysical_.push_back(physical);
            boundaryEntity_.push_back(entity);
        }
    }

    void readElements2()
    {
        const long n = in_.integer<long>("number of elements");
        if (n < 0) in_.fail("expected a non-negative number of elements");
        in_.checkCount(static_cast<std::uint64_t>(n), 8, "elements");
        std::vector<label> nodes;
        if (info_.binary)
        {
            in_.skipLine();
            long done = 0;
            while (done < n)
            {
                const int type = in_.binaryValue<int>("element block header");
                const int nFollow = in_.binaryValue<int>("element block header");
                const int nTags = in_.binaryValue<int>("element block header");
                const ElementType et = elementType(type);
                if (et.dim < 0)
                    in_.fail("unsupported element type " + std::to_string(type) +
                             " in binary element block");
                if (nFollow <= 0 || nFollow > n - done || nTags < 0 || nTags > 64)
                    in_.fail("corrupt binary element block header");
                const std::size_t ints = static_cast<std::size_t>(1 + nTags + et.nodes);
                const char* p =
                    in_.binary(static_cast<std::size_t>(nFollow) * ints * 4, "element data");
                std::vector<int> rec(ints);
                nodes.resize(et.nodes);
                for (int e = 0; e < nFollow; ++e)
                {
                    std::memcpy(rec.data(), p + e * ints * 4, ints * 4);
                    const std::size_t tag = static_cast<std::size_t>(rec[0]);
                    for (int k = 0; k < et.nodes; ++k)
                        nodes[k] = node(static_cast<std::size_t>(rec[1 + nTags + k]), tag);
                    addElement(type, tag, nTags > 0 ? rec[1] : 0, nTags > 1 ? rec[2] : 0,
                               nodes.data());
                }
                done += nFollow;
            }
        }
        else if (!fastElements2(n))
        {
            for (long i = 0; i < n; ++i)
            {
                const std::size_t tag = in_.integer<std::size_t>("element number");
                const int type = in_.integer<int>("element type");
                const ElementType et = elementType(type);
                if (et.dim < 0)
                    in_.fail("unsupported element type " + std::to_string(type) + " (element " +
                             std::to_string(tag) + ")");
                const int nTags = in_.integer<int>("number of element tags");
                if (nTags < 0 || nTags > 64) in_.fail("expected a small number of element tags");
                int physical = 0, entity = 0;
                for (int k = 0; k < nTags; ++k)
                {
                    const int t = in_.integer<int>("element tag");
                    if (k == 0) physical = t;
                    if (k == 1) entity = t;
                }
                nodes.resize(et.nodes);
                for (int k = 0; k < et.nodes; ++k)
                    nodes[k] = node(in_.integer<std::size_t>("element node number"), tag);
                addElement(type, tag, physical, entity, nodes.data());
            }
        }
        in_.expect("$EndElements", "after the element list");
        for (int ph : boundaryPhysical_) anyPhysical_ = anyPhysical_ || ph != 0;
        for (int ph : cellPhysical_) anyPhysical_ = anyPhysical_ || ph != 0;
    }

    void readElements4()
    {
        const bool bin = info_.binary;
        const std::size_t nBlocks = value<std::size_t>(bin, "number of element blocks");
        const std::size_t nElements = value<std::size_t>(bin, "number of elements");
        value<std::size_t>(bin, "minimum element tag");
        value<std::size_t>(bin, "maximum element tag");
        in_.checkCount(nBlocks, bin ? 20 : 8, "element blocks");
        in_.checkCount(nElements, bin ? 16 : 4, "elements");
        std::vector<label> nodes;
        std::vector<std::size_t> rec;
        for (std::size_t b = 0; b < nBlocks; ++b)
        {
            const int dim = value<int>(bin, "entity dimension");
            const int entity = value<int>(bin, "entity tag");
            const int type = value<int>(bin, "element type");
            const std::size_t n = value<std::size_t>(bin, "number of elements in block");
            if (n > nElements) in_.fail("element block larger than the element count");
            const ElementType et = elementType(type);
            if (et.dim < 0) in_.fail("unsupported element type " + std::to_string(type));
            if (et.dim != dim)
                in_.fail("element type " + std::to_string(type) + " in an entity of dimension " +
                         std::to_string(dim));
            auto it = entityPhysical_.find({dim, entity});
            const int physical = it == entityPhysical_.end() ? 0 : it->second;
            nodes.resize(et.nodes);
            rec.resize(1 + et.nodes);
            const char* p =
                bin ? in_.binary(n * rec.size() * sizeof(std::size_t), "element data") : nullptr;
            if (bin && et.dim == 3)
            {
                volumeBlock4(p, n, et, physical, entity);
                continue;
            }
            for (std::size_t e = 0; e < n; ++e)
            {
                if (bin)
                    std::memcpy(rec.data(), p + e * rec.size() * sizeof(std::size_t),
                                rec.size() * sizeof(std::size_t));
                else
                    for (auto& r : rec) r = in_.integer<std::size_t>("element tag or node tag");
                for (int k = 0; k < et.nodes; ++k) nodes[k] = node(rec[1 + k], rec[0]);
                addElement(type, rec[0], physical, entity, nodes.data());
            }
        }
        in_.expect("$EndElements", "after the element blocks");
    }

    // A binary volume block (the biggest block of a tet mesh): fixed-size records, converted in
    // parallel straight into the cell arrays.
    void volumeBlock4(const char* p, std::size_t n, const ElementType& et, int physical, int entity)
    {
        const std::size_t words = 1 + static_cast<std::size_t>(et.nodes);
        const std::size_t c0 = cellShape_.size();
        const std::size_t v0 = cellVertices_.values.size();
        const std::size_t corners = static_cast<std::size_t>(et.corners);
        cellShape_.resize(c0 + n, *et.shape);
        cellPhysical_.resize(c0 + n, physical);
        cellEntity_.resize(c0 + n, entity);
        cellVertices_.values.resize(v0 + n * corners);
        cellVertices_.offsets.resize(c0 + n + 1);
        auto word = [&](std::size_t e, std::size_t k)
        {
            std::uint64_t x;
            std::memcpy(&x, p + (e * words + k) * sizeof x, sizeof x);
            return x;
        };
        std::size_t firstBad = n;
#pragma omp parallel for schedule(static) reduction(min : firstBad) if (pd::worthThreads(n))
        for (std::size_t e = 0; e < n; ++e)
        {
            cellVertices_.offsets[c0 + e + 1] = static_cast<label>(v0 + (e + 1) * corners);
            for (std::size_t k = 0; k < static_cast<std::size_t>(et.nodes); ++k)
            {
                const label index = tagToNode_.find(word(e, 1 + k));
                if (index == NO_INDEX) firstBad = std::min(firstBad, e);
                if (k < corners) cellVertices_.values[v0 + e * corners + k] = index;
            }
        }
        if (firstBad < n)
            for (std::size_t k = 0; k < static_cast<std::size_t>(et.nodes); ++k)
                node(word(firstBad, 1 + k), word(firstBad, 0));
        for (std::size_t e = 0; e < n; ++e) addCellTag(word(e, 0));
        if (et.higherOrder) info_.higherOrderElements += static_cast<label>(n);
    }

    void addCellTag(std::uint64_t tag)
    {
        if (consecutiveCellTags_)
        {
            if (nCellTags_ == 0) firstCellTag_ = tag;
            if (tag == firstCellTag_ + nCellTags_)
            {
                ++nCellTags_;
                return;
            }
            consecutiveCellTags_ = false;
            cellTag_.resize(nCellTags_);
            std::iota(cellTag_.begin(), cellTag_.end(), firstCellTag_);
        }
        cellTag_.push_back(tag);
    }

    // ---- fast paths for msh 2.2 ASCII (see LineScanner) ----

    // The body of a line-structured section: from after the current (count) line to the start
    // of the `endTag` line; false if the layout is not that simple.
    bool sectionBody(const char* endTag, const char*& begin, const char*& end)
    {
        LineScanner rest(in_.position(), in_.end());
        if (!rest.endLine()) return false;
        begin = rest.position();
        end = findTag(begin, in_.end(), endTag);
        if (!end) return false;
        return end == begin || end[-1] == '\n';
    }

    // Nodes "tag x y z", one per line; false (nothing changed) to fall back to the serial
    // parser. Count, then fill (as fastElements2): each chunk's lines are counted first, so
    // the coordinates are parsed straight into their place.
    bool fastNodes2(long n)
    {
        const char *begin, *end;
        if (!sectionBody("$EndNodes", begin, end)) return false;
        const std::vector<const char*> cuts =
            splitLines(begin, end, chunkCount(static_cast<std::size_t>(end - begin)));
        const int nChunks = static_cast<int>(cuts.size()) - 1;
        std::vector<std::size_t> nodeAt(nChunks + 1, 0);
#pragma omp parallel for schedule(static, 1) if (nChunks > 1)
        for (int k = 0; k < nChunks; ++k)
            nodeAt[k + 1] = static_cast<std::size_t>(std::count(cuts[k], cuts[k + 1], '\n'));
        for (int k = 0; k < nChunks; ++k) nodeAt[k + 1] += nodeAt[k];
        // The body ends at the start of the $EndNodes line, so every record ends in a newline.
        if (nodeAt.back() != static_cast<std::size_t>(n)) return false;
        const std::size_t p0 = points_.size();
        // The tags uninitialised (each is parsed before it is read): their first touch is the
        // parallel parse's, not a serial zeroing.
        RawVector<std::uint64_t> tags(static_cast<std::size_t>(n));
        points_.resize(p0 + static_cast<std::size_t>(n));
        Mask chunkOk(nChunks, 1);
#pragma omp parallel for schedule(static, 1) if (nChunks > 1)
        for (int k = 0; k < nChunks; ++k)
        {
            LineScanner line(cuts[k], cuts[k + 1]);
            bool ok = true;
            for (std::size_t i = nodeAt[k]; ok && i < nodeAt[k + 1]; ++i)
            {
                Vec3& x = points_[p0 + i];
                ok = line.unsignedInt(tags[i]) && line.real(x.x) && line.real(x.y) &&
                     line.real(x.z) && line.endLine();
            }
            chunkOk[k] = ok && line.atEnd();
        }
        // Commit in file order; a bad or repeated tag undoes everything and lets the serial
        // parser report it at its line.
        bool ok = std::find(chunkOk.begin(), chunkOk.end(), 0) == chunkOk.end();
        for (std::size_t i = 0; ok && i < tags.size(); ++i)
        {
            const Vec3& x = points_[p0 + i];
            ok = tags[i] != 0 && tags[i] <= 2'000'000'000 && std::isfinite(x.x) &&
                 std::isfinite(x.y) && std::isfinite(x.z) &&
                 tagToNode_.insert(tags[i], static_cast<label>(p0 + i));
        }
        if (!ok)
        {
            points_.clear();
            tagToNode_.reset(static_cast<std::size_t>(n), static_cast<std::size_t>(n));
            return false;
        }
        in_.jump(end, 1 + static_cast<long>(n));
        return true;
    }

    // What the count pass finds in one chunk of element lines (ok false: not for the fast path).
    struct ElementChunkCount
    {
        bool ok = true;
        long elements = 0;
        label higherOrder = 0;
        std::size_t cells = 0, cellValues = 0, faces = 0, faceValues = 0;
        std::uint64_t firstCellTag = 0;
        bool consecutiveCellTags = true;
    };
    static constexpr std::uint64_t intMax = 2147483647;

    // The count pass over one chunk: only the element number and type of every line.
    static ElementChunkCount countElementLines(const char* begin, const char* end)
    {
        ElementChunkCount c;
        LineScanner line(begin, end);
        while (!line.atEnd())
        {
            std::uint64_t tag, type;
            c.ok = line.unsignedInt(tag) && line.unsignedInt(type) && type <= intMax;
            const ElementType et = c.ok ? elementType(static_cast<int>(type)) : ElementType{};
            c.ok = c.ok && et.dim >= 0;
            if (!c.ok) break;
            line.skipLine();
            ++c.elements;
            if (et.dim < 2) continue;
            if (et.higherOrder) ++c.higherOrder;
            if (et.dim == 3)
            {
                if (c.cells == 0)
                    c.firstCellTag = tag;
                else if (tag != c.firstCellTag + c.cells)
                    c.consecutiveCellTags = false;
                ++c.cells;
                c.cellValues += static_cast<std::size_t>(et.corners);
            }
            else
            {
                ++c.faces;
                c.faceValues += static_cast<std::size_t>(et.corners);
            }
        }
        return c;
    }

    // Where each chunk's cells, faces and their vertex lists start, relative to the arrays'
    // sizes before the section (prefix sums of the counts; the last entry is the total).
    struct ElementPlaces
    {
        std::vector<std::size_t> cellAt, cellValueAt, faceAt, faceValueAt;
    };

    static ElementPlaces elementPlaces(const std::vector<ElementChunkCount>& counts)
    {
        const std::size_t nChunks = counts.size();
        ElementPlaces at{
            std::vector<std::size_t>(nChunks + 1, 0), std::vector<std::size_t>(nChunks + 1, 0),
            std::vector<std::size_t>(nChunks + 1, 0), std::vector<std::size_t>(nChunks + 1, 0)};
        for (std::size_t k = 0; k < nChunks; ++k)
        {
            at.cellAt[k + 1] = at.cellAt[k] + counts[k].cells;
            at.cellValueAt[k + 1] = at.cellValueAt[k] + counts[k].cellValues;
            at.faceAt[k + 1] = at.faceAt[k] + counts[k].faces;
            at.faceValueAt[k + 1] = at.faceValueAt[k] + counts[k].faceValues;
        }
        return at;
    }

    // Element numbers that continue the run so far are only counted (addCellTag); whether
    // this section's do, and the run's first tag afterwards.
    struct CellTagRun
    {
        bool counted;
        std::uint64_t firstTag;
        bool anyTag;
    };

    CellTagRun cellTagRun(const std::vector<ElementChunkCount>& counts) const
    {
        CellTagRun run{consecutiveCellTags_, firstCellTag_, nCellTags_ > 0};
        std::uint64_t nextTag = firstCellTag_ + nCellTags_;
        for (const ElementChunkCount& c : counts)
        {
            if (c.cells == 0) continue;
            if (!c.consecutiveCellTags || (run.anyTag && c.firstCellTag != nextTag))
                run.counted = false;
            if (!run.anyTag) run.firstTag = c.firstCellTag;
            run.anyTag = true;
            nextTag = c.firstCellTag + c.cells;
        }
        return run;
    }

    // Sizes of every per-cell and per-face array (to make room, or to undo).
    void resizeElementArrays(std::size_t nc, std::size_t ncv, std::size_t nf, std::size_t nfv,
                             std::size_t nt)
    {
        cellShape_.resize(nc);
        cellPhysical_.resize(nc);
        cellEntity_.resize(nc);
        cellVertices_.values.resize(ncv);
        cellVertices_.offsets.resize(nc + 1);
        boundaryPhysical_.resize(nf);
        boundaryEntity_.resize(nf);
        boundaryFaces_.values.resize(nfv);
        boundaryFaces_.offsets.resize(nf + 1);
        cellTag_.resize(nt);
    }

    // The array sizes before the section: where its elements go.
    struct ElementBase
    {
        std::size_t cell, cellValue, face, faceValue, tag;
    };

    // The fill pass over chunk k: parses its lines straight into their place; false when a
    // line is not for the fast path (the serial parser then reports it).
    bool fillElementLines(const char* begin, const char* end, const ElementBase& base,
                          const ElementPlaces& at, int k, bool countTags,
                          const std::vector<label>& tagToNode)
    {
        std::size_t cell = base.cell + at.cellAt[k], cellValue = base.cellValue + at.cellValueAt[k];
        std::size_t face = base.face + at.faceAt[k], faceValue = base.faceValue + at.faceValueAt[k];
        const std::size_t cellEnd = base.cell + at.cellAt[k + 1];
        const std::size_t faceEnd = base.face + at.faceAt[k + 1];
        LineScanner line(begin, end);
        label nodes[64];
        bool ok = true;
        while (ok && !line.atEnd())
        {
            std::uint64_t tag, type, nTags, t;
            ok = line.unsignedInt(tag) && line.unsignedInt(type) && type <= intMax &&
                 line.unsignedInt(nTags) && nTags <= 64;
            const ElementType et = ok ? elementType(static_cast<int>(type)) : ElementType{};
            ok = ok && et.dim >= 0;
            int physical = 0, entity = 0;
            for (std::uint64_t i = 0; ok && i < nTags; ++i)
            {
                ok = line.unsignedInt(t) && t <= intMax;
                if (i == 0) physical = static_cast<int>(t);
                if (i == 1) entity = static_cast<int>(t);
            }
            for (int i = 0; ok && i < et.nodes; ++i)
            {
                ok = line.unsignedInt(t) && t < tagToNode.size() && tagToNode[t] != NO_INDEX;
                if (ok) nodes[i] = tagToNode[t];
            }
            ok = ok && line.endLine();
            if (!ok || et.dim < 2) continue;
            if (et.dim == 3)
            {
                // The count pass read the same types; the guards only keep writes in place.
                ok = cell < cellEnd;
                if (!ok) break;
                cellShape_[cell] = *et.shape;
                cellPhysical_[cell] = physical;
                cellEntity_[cell] = entity;
                if (!countTags) cellTag_[base.tag + cell - base.cell] = tag;
                std::copy(nodes, nodes + et.corners,
                          cellVertices_.values.begin() + static_cast<std::ptrdiff_t>(cellValue));
                cellValue += static_cast<std::size_t>(et.corners);
                cellVertices_.offsets[++cell] = static_cast<label>(cellValue);
            }
            else
            {
                ok = face < faceEnd;
                if (!ok) break;
                boundaryPhysical_[face] = physical;
                boundaryEntity_[face] = entity;
                std::copy(nodes, nodes + et.corners,
                          boundaryFaces_.values.begin() + static_cast<std::ptrdiff_t>(faceValue));
                faceValue += static_cast<std::size_t>(et.corners);
                boundaryFaces_.offsets[++face] = static_cast<label>(faceValue);
            }
        }
        return ok && cell == cellEnd && face == faceEnd;
    }

    // Elements "tag type nTags tags... nodes...", one per line; false (nothing changed) to
    // fall back to the serial parser. Count, then fill: a first pass over each chunk reads
    // only the element number and type of every line, which fixes each chunk's place in the
    // final arrays; the second parses the lines straight into that place. Per-chunk arrays
    // and their concatenation would leave freed blocks in the heap under every later peak (the
    // count pass costs less than the copies it replaces: bench/MEASUREMENTS.md).
    bool fastElements2(long n)
    {
        const char *begin, *end;
        if (!sectionBody("$EndElements", begin, end)) return false;
        const std::vector<const char*> cuts =
            splitLines(begin, end, chunkCount(static_cast<std::size_t>(end - begin)));
        const int nChunks = static_cast<int>(cuts.size()) - 1;
        std::vector<ElementChunkCount> counts(nChunks);
#pragma omp parallel for schedule(static, 1) if (nChunks > 1)
        for (int k = 0; k < nChunks; ++k) counts[k] = countElementLines(cuts[k], cuts[k + 1]);
        long total = 0;
        for (const ElementChunkCount& c : counts)
        {
            if (!c.ok) return false;
            total += c.elements;
        }
        if (total != n) return false;

        const ElementPlaces at = elementPlaces(counts);
        const CellTagRun tags = cellTagRun(counts);
        if (!tags.counted && consecutiveCellTags_)
        {
            cellTag_.resize(nCellTags_);
            std::iota(cellTag_.begin(), cellTag_.end(), firstCellTag_);
            consecutiveCellTags_ = false;
        }

        const ElementBase base{cellShape_.size(), cellVertices_.values.size(),
                               static_cast<std::size_t>(boundaryFaces_.size()),
                               boundaryFaces_.values.size(), cellTag_.size()};
        resizeElementArrays(base.cell + at.cellAt.back(), base.cellValue + at.cellValueAt.back(),
                            base.face + at.faceAt.back(), base.faceValue + at.faceValueAt.back(),
                            tags.counted ? base.tag : base.tag + at.cellAt.back());
        const std::vector<label>& tagToNode =
            tagToNode_.dense(); // misses fall back to the serial parser
        Mask chunkOk(nChunks, 1);
#pragma omp parallel for schedule(static, 1) if (nChunks > 1)
        for (int k = 0; k < nChunks; ++k)
            chunkOk[k] =
                fillElementLines(cuts[k], cuts[k + 1], base, at, k, tags.counted, tagToNode);
        if (std::find(chunkOk.begin(), chunkOk.end(), 0) != chunkOk.end())
        {
            resizeElementArrays(base.cell, base.cellValue, base.face, base.faceValue, base.tag);
            return false;
        }
        for (const ElementChunkCount& c : counts) info_.higherOrderElements += c.higherOrder;
        if (tags.counted && tags.anyTag)
        {
            firstCellTag_ = tags.firstTag;
            nCellTags_ += at.cellAt.back();
        }
        in_.jump(end, 1 + n);
        return true;
    }

    // ---- assembling the ShapeMesh ----
    ShapeMesh finish()
    {
        ShapeMesh mesh;
        mesh.points = std::move(points_);
        mesh.cellShape = std::move(cellShape_);
        mesh.cellTag = std::move(cellTag_);
        mesh.firstCellTag = firstCellTag_;
        mesh.cellVertices = std::move(cellVertices_);
        mesh.boundaryFaces = std::move(boundaryFaces_);

        // Patches: physical surfaces when the file has physical groups, else elementary ones.
        std::map<std::pair<int, int>, label> patchIndex; // (kind, tag), kind 0 physical, 1 entity
        std::vector<std::pair<std::pair<int, int>, std::string>> patchList;
        const label nElements = mesh.boundaryFaces.size();
        mesh.boundaryPatch.resize(nElements);
        for (label e = 0; e < nElements; ++e)
        {
            const int ph = boundaryPhysical_[e];
            const std::pair<int, int> key =
                (anyPhysical_ && ph != 0) ? std::pair{0, ph} : std::pair{1, boundaryEntity_[e]};
            auto [it, inserted] = patchIndex.try_emplace(key, 0);
            if (inserted)
            {
                std::string name;
                if (key.first == 0)
                {
                    auto nameIt = physicalNames_.find({2, ph});
                    name = nameIt != physicalNames_.end() ? nameIt->second
                                                          : "patch" + std::to_string(ph);
                }
                else
                    name = "surface_" + std::to_string(key.second);
                patchList.push_back({key, name});
            }
        }
        // Patches in order of their tags (physical groups first), so output is stable.
        std::sort(patchList.begin(), patchList.end());
        for (std::size_t i = 0; i < patchList.size(); ++i)
        {
            patchIndex[patchList[i].first] = static_cast<label>(i);
            mesh.patchNames.push_back(foamWord(patchList[i].second));
        }
        for (label e = 0; e < nElements; ++e)
        {
            const int ph = boundaryPhysical_[e];
            const std::pair<int, int> key =
                (anyPhysical_ && ph != 0) ? std::pair{0, ph} : std::pair{1, boundaryEntity_[e]};
            mesh.boundaryPatch[e] = patchIndex[key];
        }

        // Regions: physical volumes.
        const label nCells = static_cast<label>(mesh.cellShape.size());
        mesh.cellRegion.assign(nCells, NO_INDEX);
        std::map<int, label> regionIndex;
        // Cells come in runs of one volume: a map lookup per run, not per cell (two per cell
        // were 0.6 ms of the 300k-tet cube's serial read).
        for (label c = 0, last = 0; c < nCells; ++c)
            if (cellPhysical_[c] != 0 && cellPhysical_[c] != last)
                regionIndex.try_emplace(last = cellPhysical_[c], 0);
        for (auto& [tag, index] : regionIndex)
        {
            index = static_cast<label>(mesh.regionNames.size());
            auto nameIt = physicalNames_.find({3, tag});
            mesh.regionNames.push_back(foamWord(
                nameIt != physicalNames_.end() ? nameIt->second : "zone" + std::to_string(tag)));
        }
        for (label c = 0, last = 0, region = NO_INDEX; c < nCells; ++c)
        {
            if (cellPhysical_[c] == 0) continue;
            if (cellPhysical_[c] != last) region = regionIndex[last = cellPhysical_[c]];
            mesh.cellRegion[c] = region;
        }
        return mesh;
    }

    std::string path_;
    FileBytes bytes_;
    TextCursor in_;
    GmshInfo& info_;
    std::map<std::pair<int, int>, std::string> physicalNames_;
    std::map<std::pair<int, int>, int> entityPhysical_;
    bool anyPhysical_ = false;
    std::vector<Vec3> points_;
    NodeTagMap tagToNode_;
    std::vector<CellShape> cellShape_;
    // Volume element numbers, for messages: usually consecutive, then only the first is kept.
    std::vector<std::uint64_t> cellTag_;
    std::uint64_t firstCellTag_ = 1;
    std::size_t nCellTags_ = 0;
    bool consecutiveCellTags_ = true;
    labelCompactList cellVertices_;
    std::vector<int> cellPhysical_, cellEntity_;
    labelCompactList boundaryFaces_;
    std::vector<int> boundaryPhysical_, boundaryEntity_;
};

} // namespace

ShapeMesh readGmsh(const std::string& path, GmshInfo& info)
{
    GmshReader reader(path, readFileBytes(path), info);
    return reader.read();
}

} // namespace pd
