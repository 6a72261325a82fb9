#pragma once
// The fuzz targets: each feeds one input through a loader, validator or importer of
// rearrange_planner. Bad input must end in InputError (the CLI's exit 2); anything else that
// escapes (another exception, a sanitizer report, a broken round trip, a non-finite cost) is a
// bug. The same functions drive libFuzzer (fuzz/entry.cpp) and the corpus replay GTest
// (tests/fuzz_corpus_test.cpp), so every committed input stays a regression test.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace rearrange::fuzz {

struct FuzzTarget {
  const char* name;  // also the corpus folder: fuzz/corpus/<name>/
  // Returns normally for accepted input and for InputError; throws std::logic_error for a
  // property that does not hold, and lets every other exception through.
  void (*run)(const std::string& input);
};

const std::vector<FuzzTarget>& fuzzTargets();
const FuzzTarget* findFuzzTarget(const std::string& name);

}  // namespace rearrange::fuzz
