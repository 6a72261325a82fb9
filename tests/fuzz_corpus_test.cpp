// Replays every committed fuzz input (fuzz/corpus/<target>/) through its target, compiled
// without libFuzzer, so inputs that once crashed stay regression tests in the default suite.
// The named tests below are the findings of tools/fuzz, each with the answer it must now get.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "rearrange/common/input_error.h"
#include "rearrange/common/json_reader.h"
#include "rearrange/tabletop/instance.h"
#include "rearrange/tabletop/io.h"
#include "support/cli_runner.h"
#include "targets.h"

namespace rearrange {
namespace {

namespace fs = std::filesystem;
using testing::readText;

std::vector<fs::path> corpusFiles(const std::string& target) {
  std::vector<fs::path> files;
  const fs::path dir = fs::path(REARRANGE_FUZZ_CORPUS) / target;
  if (fs::is_directory(dir))
    for (const auto& e : fs::directory_iterator(dir))
      if (e.is_regular_file()) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

TEST(FuzzCorpus, EveryTargetHasSeedsAndEverySeedPasses) {
  ASSERT_EQ(fuzz::fuzzTargets().size(), 9u);
  for (const fuzz::FuzzTarget& t : fuzz::fuzzTargets()) {
    const auto files = corpusFiles(t.name);
    EXPECT_GE(files.size(), 3u) << t.name;
    for (const fs::path& f : files) {
      SCOPED_TRACE(f.string());
      EXPECT_NO_THROW(t.run(readText(f.string())));
    }
  }
}

// Inputs that must be rejected cleanly: the target swallows InputError, so check the message.
std::string inputErrorOf(const std::string& text) {
  try {
    tabletop::instanceFromJson(parseJson(text, "input"));
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// Found by reading, confirmed outside the fuzzer (whose inputs are too short to reach it): a
// million nested brackets parsed fine, and then the recursive dump() behind every message
// overflowed the stack.
TEST(FuzzFindings, DeeplyNestedInputIsRejectedWhileParsing) {
  const std::string deep = std::string(1000000, '[') + std::string(1000000, ']');
  EXPECT_NE(inputErrorOf(deep).find("input: not valid JSON (nested deeper than 100 levels)"), std::string::npos);
  const std::string in_field = R"({"type": )" + std::string(200, '[') + std::string(200, ']') + "}";
  EXPECT_NE(inputErrorOf(in_field).find("nested deeper than 100 levels"), std::string::npos);
  // our own formats nest four levels at most, far from the limit
  EXPECT_EQ(inputErrorOf(readText(std::string(REARRANGE_SCENES) + "/default.json")), "");
}

// Found by a hand-made seed (fuzz/corpus/tabletop_instance/tiny-radii.json), reported by UBSan
// under tools/fuzz: the overlap grid's cells were as wide as the largest diameter, so radii of
// 1e-300 made cell indices of 1e302, out of range of long.
TEST(FuzzFindings, TinyRadiiDoNotOverflowTheOverlapGrid) {
  const std::string text = readText(std::string(REARRANGE_FUZZ_CORPUS) + "/tabletop_instance/tiny-radii.json");
  EXPECT_EQ(inputErrorOf(text), "");
  const std::vector<double> tiny = {1e-300, 1e-300, 1e-300};
  EXPECT_EQ(tabletop::findOverlap(tiny, {{500, 500}, {600, 600}, {0, 1000}}), std::make_pair(-1, -1));
  EXPECT_EQ(tabletop::findOverlap(tiny, {{500, 500}, {600, 600}, {500, 500}}), std::make_pair(0, 2));
  // mixed sizes: the big disk still finds the tiny one inside it
  EXPECT_EQ(tabletop::findOverlap({0.1, 1e-300}, {{0.5, 0.5}, {0.55, 0.5}}), std::make_pair(0, 1));
}

}  // namespace
}  // namespace rearrange
