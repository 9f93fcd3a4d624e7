#pragma once
// TextCursor: a fast tokenizer over a whole file held in memory, tracking line numbers for
// "file:line: expected ..." errors; numbers are parsed with std::from_chars. It also reads the
// raw binary blocks embedded in Gmsh and OpenFOAM files.
#include "core/Error.hpp"

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <vector>

namespace pd
{

// The bytes of a whole file: a regular file is memory-mapped (read straight from the page
// cache: no zero-filled buffer, no copy), a *.gz file is decompressed into memory.
class FileBytes
{
  public:
    FileBytes() = default;
    explicit FileBytes(std::vector<char> bytes)
        : owned_(std::move(bytes)), data_(owned_.data()), size_(owned_.size())
    {
    }
    FileBytes(const char* mapped, std::size_t size) : data_(mapped), size_(size), mapped_(true) {}
    FileBytes(FileBytes&& other) noexcept { *this = std::move(other); }
    FileBytes& operator=(FileBytes&& other) noexcept;
    FileBytes(const FileBytes&) = delete;
    FileBytes& operator=(const FileBytes&) = delete;
    ~FileBytes();
    const char* data() const { return data_; }
    std::size_t size() const { return size_; }

  private:
    std::vector<char> owned_;
    const char* data_ = nullptr;
    std::size_t size_ = 0;
    bool mapped_ = false;
};

// Reads a whole file (transparently gunzipping *.gz); throws InputError.
FileBytes readFileBytes(const std::string& path);

class TextCursor
{
  public:
    TextCursor(std::string fileName, const char* begin, const char* end)
        : file_(std::move(fileName)), begin_(begin), pos_(begin), end_(end)
    {
        // An empty file's buffer may be null, and no arithmetic is defined on a null pointer.
        static constexpr char empty = '\0';
        if (!begin_) begin_ = pos_ = end_ = &empty;
    }

    const std::string& file() const { return file_; }
    long line() const { return line_; }
    bool atEnd()
    {
        skipSpace();
        return pos_ >= end_;
    }
    std::size_t offset() const { return static_cast<std::size_t>(pos_ - begin_); }

    [[noreturn]] void fail(const std::string& what) const { throw InputError(file_, line_, what); }

    // Skips blanks and newlines (counting lines).
    void skipSpace()
    {
        while (pos_ < end_)
        {
            const char c = *pos_;
            if (c == '\n')
                ++line_;
            else if (c != ' ' && c != '\t' && c != '\r' && c != '\f' && c != '\v')
                break;
            ++pos_;
        }
    }
    // Skips blanks, newlines and C/C++ comments (OpenFOAM files).
    void skipSpaceAndComments();

    // Next whitespace-delimited token (empty at end of input).
    std::string_view token()
    {
        skipSpace();
        const char* start = pos_;
        while (pos_ < end_ && !isSpace(*pos_)) ++pos_;
        return {start, static_cast<std::size_t>(pos_ - start)};
    }
    // Rest of the current line, without the newline (advances past it).
    std::string_view restOfLine()
    {
        const char* start = pos_;
        while (pos_ < end_ && *pos_ != '\n') ++pos_;
        std::string_view s(start, static_cast<std::size_t>(pos_ - start));
        if (pos_ < end_)
        {
            ++pos_;
            ++line_;
        }
        while (!s.empty() && (s.back() == '\r' || s.back() == ' ')) s.remove_suffix(1);
        return s;
    }
    // Skips to the start of the next line.
    void skipLine() { restOfLine(); }

    // The next token as an integer; `what` names it in the error ("expected <what>, found ...").
    template <class Int> Int integer(const char* what)
    {
        skipSpace();
        Int value{};
        auto [ptr, ec] = std::from_chars(pos_, end_, value);
        if (ec != std::errc() || (ptr < end_ && !isSpace(*ptr) && !isDelimiter(*ptr)))
            fail(std::string("expected ") + what + describeFound());
        pos_ = ptr;
        return value;
    }
    // The next token as a finite real; `what` as for integer().
    double real(const char* what)
    {
        skipSpace();
        double value = 0;
        const char* start = (pos_ < end_ && *pos_ == '+') ? pos_ + 1 : pos_;
        auto [ptr, ec] = std::from_chars(start, end_, value);
        if (ec != std::errc() || (ptr < end_ && !isSpace(*ptr) && !isDelimiter(*ptr)))
            fail(std::string("expected ") + what + describeFound());
        // nan and inf parse, but no mesh coordinate or length can be either.
        if (!std::isfinite(value))
            fail(std::string("expected ") + what + " (a finite number)" + describeFound());
        pos_ = ptr;
        return value;
    }
    // Fails unless `count` items of at least `minBytes` bytes each fit in the rest of the file:
    // a count read from a header is checked before anything is allocated for it, so a corrupt
    // header is an error instead of an out-of-memory kill.
    void checkCount(std::uint64_t count, std::size_t minBytes, const char* what) const
    {
        const auto left = static_cast<std::uint64_t>(end_ - pos_);
        if (count > left / minBytes)
            fail("the file declares " + std::to_string(count) + " " + what + ", but only " +
                 std::to_string(left) + " bytes follow (at least " + std::to_string(minBytes) +
                 " per item): truncated or corrupt file");
    }
    // Requires the next token to be `word`; `context` (optional) follows it in the error
    // ("expected 'word' <context>, found ...").
    void expect(std::string_view word, const char* context = nullptr)
    {
        const std::string_view t = token();
        if (t != word)
            fail("expected '" + std::string(word) + "'" +
                 (context ? std::string(" ") + context : "") +
                 (t.empty() ? ", found end of file"
                            : ", found '" + std::string(t.substr(0, 40)) + "'"));
    }
    // Requires the next character after blanks, newlines and comments to be c, and passes it.
    void expectChar(char c)
    {
        skipSpaceAndComments();
        if (pos_ >= end_ || *pos_ != c) fail(std::string("expected '") + c + "'" + describeFound());
        ++pos_;
    }
    // Whether the next character after blanks, newlines and comments is c (not passed).
    bool peekChar(char c)
    {
        skipSpaceAndComments();
        return pos_ < end_ && *pos_ == c;
    }

    // The next `bytes` raw bytes (a binary block), passed; `what` names the block in the error
    // when fewer are left.
    const char* binary(std::size_t bytes, const char* what)
    {
        if (static_cast<std::size_t>(end_ - pos_) < bytes)
            fail(std::string("unexpected end of file in binary ") + what);
        const char* p = pos_;
        pos_ += bytes;
        // Binary data may contain newline bytes; they do not count as lines.
        return p;
    }
    // The next sizeof(T) raw bytes as a T (the machine's byte order); `what` as for binary().
    template <class T> T binaryValue(const char* what)
    {
        T value;
        std::memcpy(&value, binary(sizeof(T), what), sizeof(T));
        return value;
    }
    // Advances over n characters (default one, e.g. the newline after a binary header), counting
    // the newlines among them; stops at the end.
    void advance(std::size_t n = 1)
    {
        for (std::size_t i = 0; i < n && pos_ < end_; ++i, ++pos_)
            if (*pos_ == '\n') ++line_;
    }
    char peek() const { return pos_ < end_ ? *pos_ : '\0'; }
    const char* position() const { return pos_; }
    const char* end() const { return end_; }
    // Moves forward to `p` when the caller already counted the newlines on the way (parallel
    // parsers of line-structured sections).
    void jump(const char* p, long newlines)
    {
        pos_ = p;
        line_ += newlines;
    }
    // Moves forward to `p` (inside the buffer), counting the newlines skipped.
    void seek(const char* p)
    {
        while (pos_ < p)
        {
            if (*pos_ == '\n') ++line_;
            ++pos_;
        }
    }

    static bool isSpace(char c)
    {
        return c == ' ' || c == '\n' || c == '\t' || c == '\r' || c == '\f' || c == '\v';
    }
    static bool isDelimiter(char c)
    {
        return c == '(' || c == ')' || c == ';' || c == '{' || c == '}' || c == '"';
    }

  private:
    std::string describeFound() const
    {
        if (pos_ >= end_) return ", found end of file";
        const char* e = pos_;
        while (e < end_ && !isSpace(*e) && e - pos_ < 40) ++e;
        return ", found '" + std::string(pos_, e) + "'";
    }

    std::string file_;
    const char* begin_;
    const char* pos_;
    const char* end_;
    long line_ = 1;
};

} // namespace pd
