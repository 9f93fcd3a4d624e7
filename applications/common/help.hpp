#pragma once
// The applications' -help and -version in OpenFOAM's form: single-dash options ("-case <dir>"),
// sorted by name, descriptions wrapped at 80 columns, then the exit statuses. The man pages
// (share/man/man1) are generated from this text at build time (cmake/help2man.py).
#include <boost/program_options.hpp>

#include <ostream>
#include <string>
#include <utility>
#include <vector>

namespace pd
{

struct HelpText
{
    std::string usage;       // e.g. "polyDual [OPTIONS] <input>"
    std::string description; // paragraphs separated by "\n\n"; wrapped when printed
    std::vector<std::pair<std::string, std::string>> exitStatus; // status, meaning
};

// Prints the help: "Usage:", the description, "Options:" (every option of `options` as
// -name <arg>, with its default), "Exit status:".
void printHelp(std::ostream& os, const HelpText& help,
               const boost::program_options::options_description& options);

// "NAME VERSION (git COMMIT)": the project version and the commit this binary was built from
// (embedded at build time; "unknown" outside a git checkout unless POLYDUAL_GIT_COMMIT was set).
std::string versionLine(const std::string& application);

// The command-line style the applications share: OpenFOAM's single-dash long options
// (-case DIR), with the double-dash spellings (--case DIR) still accepted.
int commandLineStyle();

} // namespace pd
