// Help generated from the declarations (issue 13): for every subcommand of the command tree the
// program's --help exits 0 and shows every option the parser declares, with its default; what
// the help and the docs say of flags names only declared ones.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "commands.h"
#include "support/cli_runner.h"

namespace rearrange::testing {
namespace {

namespace fs = std::filesystem;

// The tree as the program declares it.
struct Tree {
  cli::Commands commands{"test", "rearrange test"};
  Tree() { cli::declareCommands(commands); }
};

// Every subcommand below `app`, depth first.
void collect(const CLI::App& app, std::vector<const CLI::App*>& out) {
  for (const CLI::App* s : app.get_subcommands({})) {
    out.push_back(s);
    collect(*s, out);
  }
}

// The path after "rearrange " ("lattice plan").
std::string words(const CLI::App& app) {
  const std::string path = cli::commandPath(app);
  return path.substr(path.find(' ') + 1);
}

// The --flags a text mentions.
std::set<std::string> flagsIn(const std::string& text) {
  static const std::regex flag(R"((^|[^-\w])(--[a-z][a-z0-9-]*))");
  std::set<std::string> out;
  for (std::sregex_iterator it(text.begin(), text.end(), flag), end; it != end; ++it) out.insert((*it)[2]);
  return out;
}

// The help line of option `name`: from the name to the end of its (possibly wrapped)
// description.
std::string helpLine(const std::string& help, const std::string& name) {
  const std::regex line("\n  (-[a-zA-Z],)?" + name + "[ \n][^\n]*(\n {30}[^\n]*)*");
  std::smatch m;
  if (!std::regex_search(help, m, line)) return "";
  return std::regex_replace(m.str(), std::regex("\\s+"), " ");  // wrapped lines joined
}

TEST(CliHelp, EverySubcommandsHelpShowsEveryDeclaredOptionAndItsDefault) {
  Tree tree;
  std::vector<const CLI::App*> subs;
  collect(tree.commands.root(), subs);
  ASSERT_GE(subs.size(), 15u);  // the 14 that work, and lattice
  for (const CLI::App* sub : subs) {
    SCOPED_TRACE(words(*sub));
    const CliResult r = runCli(words(*sub) + " --help");
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(r.err, "");
    EXPECT_NE(r.out.find("usage: " + cli::commandPath(*sub)), std::string::npos) << r.out;
    EXPECT_NE(r.out.find(sub->get_description()), std::string::npos) << r.out;
    EXPECT_NE(r.out.find(sub->get_footer()), std::string::npos) << r.out;
    for (const CLI::Option* o : sub->get_options()) {
      if (o->get_positional()) {
        EXPECT_NE(r.out.find("\n  " + o->get_name(true)), std::string::npos) << o->get_name(true) << "\n" << r.out;
        continue;
      }
      const std::string line = helpLine(r.out, o->get_name());
      EXPECT_NE(line, "") << o->get_name() << " is not in the help:\n" << r.out;
      if (!o->get_default_str().empty() && !o->get_required()) {
        EXPECT_NE(line.find("default " + o->get_default_str()), std::string::npos) << line;
      }
    }
    // the descriptions and footers speak of declared flags only
    for (const std::string& f : flagsIn(r.out))
      EXPECT_NE(sub->get_option_no_throw(f), nullptr) << f << " is mentioned but not declared:\n" << r.out;
    // every subcommand of a group is listed in its help
    for (const CLI::App* s : sub->get_subcommands({}))
      EXPECT_NE(r.out.find("\n  " + s->get_name()), std::string::npos) << s->get_name();
  }
}

TEST(CliHelp, DefaultsTheDocsPromiseAreShown) {
  const auto line = [](const std::string& cmd, const std::string& flag) {
    return helpLine(runCli(cmd + " --help").out, flag);
  };
  EXPECT_NE(line("plan", "--time-limit").find("default 10)"), std::string::npos);
  EXPECT_NE(line("lattice plan", "--time-limit").find("default 10)"), std::string::npos);
  EXPECT_NE(line("generate", "--time-limit").find("default 60)"), std::string::npos);
  EXPECT_NE(line("lattice simulate", "--time-limit").find("default 600)"), std::string::npos);
  EXPECT_NE(line("simulate", "--tolerance").find("default 5)"), std::string::npos);
  EXPECT_NE(line("render", "--width").find("default 800)"), std::string::npos);
  EXPECT_NE(line("lattice render", "--width").find("default 800)"), std::string::npos);
  EXPECT_NE(line("lattice render", "--azimuth").find("default 70)"), std::string::npos);  // the lattice camera
  // a spec's sizes, when the spec is given
  const std::string spec = std::string(REARRANGE_SCENES) + "/experiments/strap-fig5.json";
  if (fs::exists(spec)) {
    EXPECT_NE(line("bench " + spec, "--size").find("local"), std::string::npos);
  }
}

TEST(CliHelp, RootHelpListsEverySubcommandAndVersionExitsZero) {
  Tree tree;
  std::vector<const CLI::App*> subs;
  collect(tree.commands.root(), subs);
  const CliResult r = runCli("--help");
  EXPECT_EQ(r.exit_code, 0);
  for (const CLI::App* sub : subs) EXPECT_NE(r.out.find("\n  " + words(*sub) + " "), std::string::npos) << words(*sub);
  const CliResult v = runCli("--version");
  EXPECT_EQ(v.exit_code, 0);
  EXPECT_EQ(v.out.rfind("rearrange ", 0), 0u) << v.out;
}

// --version names the commit the build was made from at build time, not at configure time: in a
// checkout whose HEAD is older than the program (a build after the last commit, as in CI), it
// starts with HEAD's hash. A program older than HEAD (a commit since the build) is skipped.
TEST(CliHelp, VersionNamesTheCommitBuilt) {
  const fs::path root = fs::path(REARRANGE_SCENES).parent_path();
  ScratchDir dir;
  const std::string head_file = dir.file("head");
  if (std::system(("git -C '" + root.string() + "' log -1 --format='%H %ct' > '" + head_file +
                   "' 2>/dev/null")
                      .c_str()) != 0)
    GTEST_SKIP() << "not a git checkout: " << root;
  std::istringstream in(readText(head_file));
  std::string head;
  long long committed = 0;
  in >> head >> committed;
  ASSERT_EQ(head.size(), 40u) << head;
  const auto built = std::chrono::duration_cast<std::chrono::seconds>(
                         fs::last_write_time(REARRANGE_CLI).time_since_epoch() -
                         fs::file_time_type::clock::now().time_since_epoch() +
                         std::chrono::system_clock::now().time_since_epoch())
                         .count();
  if (built < committed) GTEST_SKIP() << "the program is older than HEAD " << head;
  const CliResult v = runCli("--version");
  EXPECT_NE(v.out.find("(commit " + head), std::string::npos) << v.out << " HEAD " << head;
}

// Every "rearrange SUBCOMMAND ... --flag" in the README and the docs names a declared flag.
TEST(CliHelp, DocsMentionOnlyDeclaredFlags) {
  Tree tree;
  const fs::path root = fs::path(REARRANGE_SCENES).parent_path();
  std::vector<fs::path> docs = {root / "README.md"};
  for (const char* dir : {"docs", "examples"})
    for (const auto& e : fs::recursive_directory_iterator(root / dir))
      if (e.path().extension() == ".md") docs.push_back(e.path());
  std::size_t checked = 0;
  for (const fs::path& doc : docs) {
    const std::string text = readText(doc.string());
    std::size_t line_no = 1, start = 0;
    for (std::size_t end; start < text.size(); start = end + 1, ++line_no) {
      end = text.find('\n', start);
      if (end == std::string::npos) end = text.size();
      const std::string line = text.substr(start, end - start);
      for (std::size_t at = line.find("rearrange "); at != std::string::npos; at = line.find("rearrange ", at + 1)) {
        // the command's words up to a closing backtick or a comment
        std::string rest = line.substr(at + 10);
        rest = rest.substr(0, std::min(rest.find('`'), rest.find(" #")));
        rest = std::regex_replace(rest, std::regex("\"[^\"]*\""), "\"\"");  // an external command's own flags
        std::istringstream ws(rest);
        const CLI::App* app = &tree.commands.root();
        for (std::string w; ws >> w;) {
          const auto subs = app->get_subcommands([&](const CLI::App* s) { return s->get_name() == w; });
          if (subs.empty()) break;
          app = subs.front();
        }
        if (app == &tree.commands.root()) continue;
        for (const std::string& f : flagsIn(rest)) {
          ++checked;
          EXPECT_NE(app->get_option_no_throw(f), nullptr)
              << doc << ":" << line_no << ": " << cli::commandPath(*app) << " declares no " << f;
        }
      }
    }
  }
  EXPECT_GT(checked, 20u);
}

}  // namespace
}  // namespace rearrange::testing
