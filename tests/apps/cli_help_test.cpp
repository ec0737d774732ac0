// The command line as a whole (issue 17): `etalon help [COMMAND]` prints what `--help` prints; every command
// that works in parallel takes --threads; and docs/cli.md documents every command and every flag that
// `etalon COMMAND --help` lists, and lists no flag the command does not have.
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "support/cli_run.h"

namespace {

using etalon::test::RunEtalon;
using etalon::test::RunResult;

class CliHelp : public etalon::test::TempDirTest {
 protected:
  std::string Help(std::vector<std::string> command) {
    command.push_back("--help");
    const RunResult r = RunEtalon(command, dir_);
    EXPECT_EQ(r.code, 0) << r.err;
    return r.out;
  }
};

// The names listed under "Subcommands:" of a help text.
std::vector<std::string> SubcommandsOf(const std::string& help) {
  std::vector<std::string> names;
  std::istringstream in(help);
  std::string line;
  bool inList = false;
  const std::regex entry(R"(^  ([a-z]+)\b.*)");
  while (std::getline(in, line)) {
    if (line == "Subcommands:") {
      inList = true;
      continue;
    }
    std::smatch m;
    if (inList && std::regex_match(line, m, entry))
      names.push_back(m[1]);
    else if (inList && !line.empty() && line[0] != ' ')
      inList = false;
  }
  return names;
}

// The long flags a help text lists (the option column only, not flags its descriptions mention).
std::set<std::string> FlagsOf(const std::string& help) {
  std::set<std::string> flags;
  std::istringstream in(help);
  std::string line;
  const std::regex option(R"(^  (?:-[A-Za-z],)?(--[a-z][a-z0-9-]*)\b.*)");
  while (std::getline(in, line)) {
    std::smatch m;
    if (std::regex_match(line, m, option) && m[1] != "--help") flags.insert(m[1]);
  }
  return flags;
}

// docs/cli.md split at its "## `etalon NAME`" headings. A section of several commands ("## Search knobs
// (`recognize`, `evaluate`)") belongs to each command its heading names.
std::map<std::string, std::string> CliSections() {
  std::ifstream f(std::string(ETALON_SOURCE_DIR) + "/docs/cli.md");
  std::map<std::string, std::string> sections;
  std::string line;
  std::vector<std::string> names;
  const std::regex command(R"(^## `etalon ([a-z]+)`.*)"), named("`([a-z]+)`");
  while (std::getline(f, line)) {
    std::smatch m;
    if (std::regex_match(line, m, command)) {
      names = {m[1]};
      continue;
    }
    if (line.rfind("## ", 0) == 0) {
      names.clear();
      for (std::sregex_iterator it(line.begin(), line.end(), named), end; it != end; ++it) names.push_back((*it)[1]);
      continue;
    }
    for (const std::string& name : names) sections[name] += line + "\n";
  }
  return sections;
}

// The flags in the first cell of a section's table rows ("| `--flag ARG` | …").
std::set<std::string> TableFlagsOf(const std::string& section) {
  std::set<std::string> flags;
  std::istringstream in(section);
  std::string line;
  const std::regex flag(R"(`(?:-[A-Za-z], `)?(--[a-z][a-z0-9-]*))");
  while (std::getline(in, line)) {
    if (line.rfind("| `", 0) != 0) continue;
    const std::string cell = line.substr(1, line.find(" |", 1));
    for (std::sregex_iterator it(cell.begin(), cell.end(), flag), end; it != end; ++it) flags.insert((*it)[1]);
  }
  return flags;
}

// Every command (and demo's subcommands) with the help it prints.
std::vector<std::vector<std::string>> CommandPaths(const std::vector<std::string>& commands,
                                                   const std::vector<std::string>& demos) {
  std::vector<std::vector<std::string>> paths;
  for (const std::string& c : commands)
    if (c == "demo")
      for (const std::string& d : demos) paths.push_back({"demo", d});
    else
      paths.push_back({c});
  return paths;
}

TEST_F(CliHelp, HelpCommandPrintsWhatHelpFlagsPrint) {
  RunResult r = RunEtalon({"help"}, dir_);
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out, Help({}));
  EXPECT_NE(r.out.find("help"), std::string::npos);
  for (const std::vector<std::string>& path :
       std::vector<std::vector<std::string>>{{"render"}, {"recognize"}, {"demo"}, {"demo", "landing"}}) {
    std::vector<std::string> args = {"help"};
    args.insert(args.end(), path.begin(), path.end());
    r = RunEtalon(args, dir_);
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(r.out, Help(path)) << path.back();
  }
  etalon::test::ExpectOneLineBadInput(RunEtalon({"help", "frobnicate"}, dir_), "frobnicate");
}

TEST_F(CliHelp, EveryParallelCommandTakesThreads) {
  for (const std::vector<std::string>& path : std::vector<std::vector<std::string>>{
           {"recognize"}, {"evaluate"}, {"synth"}, {"bench"}, {"render"}, {"demo", "conveyor"}, {"demo", "landing"}})
    EXPECT_EQ(FlagsOf(Help(path)).count("--threads"), 1u) << path.back();
}

// recognize and evaluate share the search knobs: every flag of the "Search" group is on both.
TEST_F(CliHelp, RecognizeAndEvaluateShareTheSearchKnobs) {
  const std::set<std::string> rec = FlagsOf(Help({"recognize"})), ev = FlagsOf(Help({"evaluate"}));
  for (const char* knob :
       {"--threshold", "--coarsest-level", "--flat", "--no-psf", "--final-samples", "--max-scale-change",
        "--localise-step", "--sweep-step", "--no-photometric-fit", "--no-fit-climb", "--no-shape-adaptive",
        "--type-prune-margin", "--min-feature", "--min-localise-feature", "--localise-turn", "--sweep-turn",
        "--no-reuse", "--dump-correlation", "--threads"}) {
    EXPECT_EQ(rec.count(knob), 1u) << "recognize lacks " << knob;
    EXPECT_EQ(ev.count(knob), 1u) << "evaluate lacks " << knob;
  }
}

TEST_F(CliHelp, CliDocDocumentsEveryCommandAndFlag) {
  const std::vector<std::string> commands = SubcommandsOf(Help({}));
  const std::vector<std::string> demos = SubcommandsOf(Help({"demo"}));
  ASSERT_GE(commands.size(), 9u);
  ASSERT_EQ(demos, (std::vector<std::string>{"conveyor", "landing"}));
  const std::map<std::string, std::string> sections = CliSections();
  std::map<std::string, std::set<std::string>> helpFlags;  // by section
  for (const std::vector<std::string>& path : CommandPaths(commands, demos)) {
    const std::set<std::string> flags = FlagsOf(Help(path));
    helpFlags[path[0]].insert(flags.begin(), flags.end());
  }
  for (const std::string& c : commands) {
    ASSERT_EQ(sections.count(c), 1u) << "docs/cli.md has no section \"## `etalon " << c << "`\"";
    const std::string& text = sections.at(c);
    // Help → doc: each flag the command lists is in its section's text, written as `--flag….
    for (const std::string& flag : helpFlags[c]) {
      const std::regex written("`" + flag + "([^a-z0-9-]|$)");
      EXPECT_TRUE(std::regex_search(text, written)) << "docs/cli.md, etalon " << c << ": " << flag << " undocumented";
    }
    // Doc → help: each flag of the section's tables is one the command has.
    for (const std::string& flag : TableFlagsOf(text))
      EXPECT_EQ(helpFlags[c].count(flag), 1u) << "docs/cli.md, etalon " << c << ": " << flag << " is no flag of it";
  }
  // The top table names every command, and nothing is "being added".
  std::ifstream f(std::string(ETALON_SOURCE_DIR) + "/docs/cli.md");
  const std::string doc((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  EXPECT_EQ(doc.find("being added"), std::string::npos);
  for (const std::string& c : commands) EXPECT_NE(doc.find("| `" + c + "`"), std::string::npos) << c;
}

}  // namespace
