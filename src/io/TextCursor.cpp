#include "io/TextCursor.hpp"

#include <cerrno>
#include <cstdio>
#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zlib.h>

namespace pd
{

namespace
{

bool endsWith(const std::string& s, const char* suffix)
{
    const std::size_t n = std::strlen(suffix);
    return s.size() >= n && s.compare(s.size() - n, n, suffix) == 0;
}

std::vector<char> readGzip(const std::string& path)
{
    {
        // zlib reads a file without the gzip magic as plain data; a .gz that is not gzip is
        // almost always a mistake (a renamed or half-downloaded file), so it is an error.
        std::FILE* f = std::fopen(path.c_str(), "rb");
        if (!f) throw InputError(path, 0, std::string("cannot open file: ") + std::strerror(errno));
        unsigned char magic[2] = {0, 0};
        const std::size_t got = std::fread(magic, 1, 2, f);
        std::fclose(f);
        if (got != 2 || magic[0] != 0x1f || magic[1] != 0x8b)
            throw InputError(path, 0,
                             "not a gzip file: expected the gzip signature 1f 8b at byte 0");
    }
    gzFile in = gzopen(path.c_str(), "rb");
    if (!in) throw InputError(path, 0, "cannot open file");
    gzbuffer(in, 1 << 20);
    std::vector<char> data;
    std::size_t size = 0;
    data.resize(1 << 22);
    for (;;)
    {
        if (size == data.size()) data.resize(data.size() * 2);
        const int got =
            gzread(in, data.data() + size,
                   static_cast<unsigned>(std::min<std::size_t>(data.size() - size, 1u << 30)));
        if (got < 0)
        {
            gzclose(in);
            throw InputError(path, 0, "corrupt gzip data");
        }
        if (got == 0) break;
        size += static_cast<std::size_t>(got);
    }
    // A stream cut short reads without error up to the cut; gzclose reports it.
    if (gzclose(in) != Z_OK)
        throw InputError(
            path, 0, "truncated or corrupt gzip data (after " + std::to_string(size) + " bytes)");
    data.resize(size);
    return data;
}

} // namespace

FileBytes& FileBytes::operator=(FileBytes&& other) noexcept
{
    if (this == &other) return *this;
    if (mapped_) ::munmap(const_cast<char*>(data_), size_);
    owned_ = std::move(other.owned_);
    mapped_ = other.mapped_;
    size_ = other.size_;
    data_ = mapped_ ? other.data_ : owned_.data();
    other.data_ = nullptr;
    other.size_ = 0;
    other.mapped_ = false;
    return *this;
}

FileBytes::~FileBytes()
{
    if (mapped_) ::munmap(const_cast<char*>(data_), size_);
}

FileBytes readFileBytes(const std::string& path)
{
    if (endsWith(path, ".gz")) return FileBytes(readGzip(path));
    const int fd = ::open(path.c_str(), O_RDONLY);
    if (fd < 0) throw InputError(path, 0, std::string("cannot open file: ") + std::strerror(errno));
    struct stat st
    {
    };
    if (fstat(fd, &st) != 0 || !S_ISREG(st.st_mode))
    {
        ::close(fd);
        throw InputError(path, 0, "not a regular file");
    }
    const auto size = static_cast<std::size_t>(st.st_size);
    if (size == 0)
    {
        ::close(fd);
        return FileBytes{};
    }
    // Populated up front: one call maps the cached pages instead of a fault per page.
    void* mapped = ::mmap(nullptr, size, PROT_READ, MAP_PRIVATE | MAP_POPULATE, fd, 0);
    if (mapped == MAP_FAILED)
    {
        // Some file systems cannot map: read it instead.
        std::vector<char> data(size);
        std::size_t done = 0;
        while (done < data.size())
        {
            const ssize_t got = ::read(fd, data.data() + done, data.size() - done);
            if (got <= 0)
            {
                ::close(fd);
                throw InputError(path, 0, "read error");
            }
            done += static_cast<std::size_t>(got);
        }
        ::close(fd);
        return FileBytes(std::move(data));
    }
    ::close(fd);
    ::madvise(mapped, size, MADV_SEQUENTIAL);
    return FileBytes(static_cast<const char*>(mapped), size);
}

void TextCursor::skipSpaceAndComments()
{
    for (;;)
    {
        skipSpace();
        if (pos_ + 1 < end_ && pos_[0] == '/' && pos_[1] == '/')
        {
            while (pos_ < end_ && *pos_ != '\n') ++pos_;
        }
        else if (pos_ + 1 < end_ && pos_[0] == '/' && pos_[1] == '*')
        {
            pos_ += 2;
            while (pos_ + 1 < end_ && !(pos_[0] == '*' && pos_[1] == '/'))
            {
                if (*pos_ == '\n') ++line_;
                ++pos_;
            }
            pos_ = pos_ + 1 < end_ ? pos_ + 2 : end_;
        }
        else
            return;
    }
}

} // namespace pd
