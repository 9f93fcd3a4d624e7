#include "common/help.hpp"

#include <algorithm>
#include <cctype>
#include <sstream>

// Written at build time into the build tree (cmake/version.cmake): the project version and the
// git commit of the source tree.
extern const char* const polyDualVersion;
extern const char* const polyDualGitCommit;

namespace po = boost::program_options;

namespace pd
{

namespace
{

constexpr std::size_t width = 80;

// `text` as lines of at most `width` columns, the first after `firstIndent` columns already
// used, the others indented by `indent`. Newlines in `text` are spaces.
std::string wrap(const std::string& text, std::size_t firstIndent, std::size_t indent)
{
    std::istringstream words(text);
    std::string word, out;
    std::size_t column = firstIndent;
    bool lineEmpty = true;
    while (words >> word)
    {
        if (!lineEmpty && column + 1 + word.size() > width)
        {
            out += "\n" + std::string(indent, ' ');
            column = indent;
            lineEmpty = true;
        }
        if (!lineEmpty)
        {
            out += ' ';
            ++column;
        }
        out += word;
        column += word.size();
        lineEmpty = false;
    }
    return out;
}

// "-name <arg>" and the default ("" when none) of one option, from boost's own formatting
// ("arg (=value)"; a value_name replaces "arg"; "[=arg(=value)]" for an optional argument).
std::pair<std::string, std::string> nameAndDefault(const po::option_description& option)
{
    std::string name = "-" + option.long_name();
    std::string parameter = option.format_parameter(), defaultValue;
    // An optional argument (an implicit value) comes as "[=N(=0)]": shown as "[<N>]".
    if (parameter.starts_with("[="))
    {
        const auto end = parameter.find_first_of("(]");
        return {name + " [<" + parameter.substr(2, end - 2) + ">]", ""};
    }
    if (const auto open = parameter.find(" (="); open != std::string::npos)
    {
        defaultValue = parameter.substr(open + 3, parameter.size() - open - 4);
        parameter.erase(open);
    }
    if (!parameter.empty()) name += " <" + parameter + ">";
    return {name, defaultValue};
}

} // namespace

void printHelp(std::ostream& os, const HelpText& help, const po::options_description& options)
{
    os << "Usage: " << help.usage << "\n";
    std::string paragraphs = help.description;
    for (std::size_t start = 0; start < paragraphs.size();)
    {
        std::size_t end = paragraphs.find("\n\n", start);
        if (end == std::string::npos) end = paragraphs.size();
        os << "\n" << wrap(paragraphs.substr(start, end - start), 0, 0) << "\n";
        start = end + 2;
    }

    std::vector<std::pair<std::string, std::string>> rows; // -name <arg>, description
    for (const auto& option : options.options())
    {
        auto [name, defaultValue] = nameAndDefault(*option);
        std::string description = option->description();
        if (!defaultValue.empty()) description += " (default: " + defaultValue + ")";
        rows.emplace_back(name, description);
    }
    auto key = [](const std::string& s)
    {
        std::string k = s;
        std::transform(k.begin(), k.end(), k.begin(),
                       [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
        return k;
    };
    std::sort(rows.begin(), rows.end(),
              [&](const auto& a, const auto& b) { return key(a.first) < key(b.first); });
    std::size_t column = 0;
    for (const auto& row : rows) column = std::max(column, row.first.size());
    column = std::min<std::size_t>(column, 22) + 4; // OpenFOAM: names, then descriptions
    os << "\nOptions:\n";
    for (const auto& [name, description] : rows)
    {
        std::string line = "  " + name;
        if (line.size() + 2 > column)
            line += "\n" + std::string(column, ' ');
        else
            line += std::string(column - line.size(), ' ');
        os << line << wrap(description, column, column) << "\n";
    }
    os << "\nDouble-dash spellings (--case <dir>) are accepted too.\n";
    if (!help.exitStatus.empty())
    {
        os << "\nExit status:\n";
        for (const auto& [status, meaning] : help.exitStatus)
        {
            const std::string lead = "  " + status + "  ";
            os << lead << wrap(meaning, lead.size(), lead.size()) << "\n";
        }
    }
}

std::string versionLine(const std::string& application)
{
    return application + " " + polyDualVersion + " (git " + polyDualGitCommit + ")";
}

int commandLineStyle()
{
    return po::command_line_style::default_style | po::command_line_style::allow_long_disguise;
}

} // namespace pd
