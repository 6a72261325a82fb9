// libFuzzer entry point of one target, chosen at build time by REARRANGE_FUZZ_TARGET.
#include <cstdio>
#include <cstdlib>

#include "targets.h"

namespace {

const rearrange::fuzz::FuzzTarget& target() {
  static const rearrange::fuzz::FuzzTarget* t = rearrange::fuzz::findFuzzTarget(REARRANGE_FUZZ_TARGET);
  if (!t) {
    std::fprintf(stderr, "no fuzz target named %s\n", REARRANGE_FUZZ_TARGET);
    std::abort();
  }
  return *t;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  target().run(std::string(reinterpret_cast<const char*>(data), size));
  return 0;
}
