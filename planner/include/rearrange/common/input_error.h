#pragma once
// Errors in three tiers (see docs/formats.md):
//  - misuse of the API throws std::invalid_argument / std::logic_error;
//  - bad input (files, command-line values) throws InputError, whose message names the field
//    and the problem; the command-line program maps it to exit code 2;
//  - runtime outcomes (timed out, infeasible) are statuses, never exceptions.
#include <stdexcept>
#include <string>

namespace rearrange {

class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace rearrange
