#pragma once
// Errors: InputError for bad input files (reported as "file:line: message", exit 1),
// TopologyError for a mesh the dual builder cannot dual (reported against the input it came
// from, exit 1), UsageError for bad command lines (exit 2).
#include <stdexcept>
#include <string>

namespace pd
{

class InputError : public std::runtime_error
{
  public:
    // line = 0 when the error is about the file as a whole (or a byte offset in a binary part).
    InputError(const std::string& file, long line, const std::string& what)
        : std::runtime_error(format(file, line, what)), file_(file), line_(line)
    {
    }
    const std::string& file() const { return file_; }
    long line() const { return line_; }

  private:
    static std::string format(const std::string& file, long line, const std::string& what)
    {
        return line > 0 ? file + ":" + std::to_string(line) + ": " + what : file + ": " + what;
    }
    std::string file_;
    long line_;
};

// The builder knows the mesh, not the file it was read from: the caller names the input.
class TopologyError : public std::runtime_error
{
  public:
    using std::runtime_error::runtime_error;
};

class UsageError : public std::runtime_error
{
  public:
    using std::runtime_error::runtime_error;
};

} // namespace pd
