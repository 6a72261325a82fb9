#pragma once
// The command line: one CLI11 tree that every subcommand declares itself into. Each option is
// declared once, bound to its target, whose value before parsing is the default its help shows;
// with its type (strict: whole values, decimal numbers only, finite; no empty value), its checks
// (ranges, choices, shown in help) and its description. Help, usage lines and errors come from
// these declarations; every problem names the flag and exits 2 (Commands::run).
#include <CLI/CLI.hpp>

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "rearrange/common/input_error.h"

namespace rearrange::cli {

// What a subcommand does once the whole command line is parsed and checked: its exit code.
using Action = std::function<int()>;

// Bad usage found by an action (a positional that only some forms need): printed with the
// subcommand's usage line, exit 2.
class UsageError : public InputError {
 public:
  using InputError::InputError;
};

class Commands {
 public:
  Commands(const std::string& description, const std::string& version);

  CLI::App& root() { return root_; }

  // The subcommand `name` of `parent`: `summary` is its line in the parent's help and the head
  // of its own, `footer` (paragraphs) ends its --help. Without an action it only groups
  // subcommands, one of which must be given (lattice).
  CLI::App& add(CLI::App& parent, const std::string& name, const std::string& summary,
                const std::string& footer, Action action = {});

  // Parses the command line, checks that -o names none of the inputs, then runs the chosen
  // subcommand. Returns the exit code: --help and --version 0; bad usage or input 2, said on
  // stderr as "rearrange SUBCOMMAND: FLAG: problem"; an internal error 3.
  int run(int argc, const char* const* argv);

 private:
  int fail(const CLI::App& leaf, const std::string& message) const;
  std::string describe(const CLI::ParseError& e, const CLI::App& leaf) const;

  CLI::App root_;
  std::map<const CLI::App*, Action> actions_;
};

// The subcommand's path ("rearrange lattice plan") and its usage line from the declarations.
std::string commandPath(const CLI::App& app);
std::string usageLine(const CLI::App& app);

// --- checks: `shown` is how help states them; a failure reads "FLAG: must be ..., got VALUE" ---

// A check on a number option's value (already known to parse).
CLI::Validator numberCheck(const std::string& shown, const std::string& must_be,
                           std::function<bool(double)> ok);
CLI::Validator positive();                   // > 0
CLI::Validator positiveInteger();            // >= 1, "must be a positive integer"
CLI::Validator nonNegative();                // >= 0
CLI::Validator closedRange(double lo, double hi, const std::string& unit = "");  // [lo, hi]
CLI::Validator halfOpenRange(double lo, double hi, const std::string& unit = "");  // (lo, hi]
CLI::Validator oneOf(const std::vector<std::string>& choices);

// --- typed options: `type` names the value in help (SEC, N, FILE) ---

CLI::Option* option(CLI::App& app, const std::string& name, double& target, const std::string& type,
                    const std::string& help);
CLI::Option* option(CLI::App& app, const std::string& name, std::optional<double>& target,
                    const std::string& type, const std::string& help);
CLI::Option* option(CLI::App& app, const std::string& name, int& target, const std::string& type,
                    const std::string& help);
CLI::Option* option(CLI::App& app, const std::string& name, std::int64_t& target,
                    const std::string& type, const std::string& help);
CLI::Option* option(CLI::App& app, const std::string& name, std::optional<std::int64_t>& target,
                    const std::string& type, const std::string& help);
// Non-negative, up to 2^64 - 1 (seeds).
CLI::Option* option(CLI::App& app, const std::string& name, std::uint64_t& target,
                    const std::string& type, const std::string& help);
CLI::Option* option(CLI::App& app, const std::string& name, std::string& target,
                    const std::string& type, const std::string& help);
CLI::Option* option(CLI::App& app, const std::string& name, std::optional<std::string>& target,
                    const std::string& type, const std::string& help);
// Given any number of times, each value kept in order (--option NAME=VALUE).
CLI::Option* option(CLI::App& app, const std::string& name, std::vector<std::string>& target,
                    const std::string& type, const std::string& help);
// One of `choices` (a bad value is a usage error naming the option), handed to `assign`; help
// shows `shown` as the default.
CLI::Option* choiceOption(CLI::App& app, const std::string& name,
                          const std::vector<std::string>& choices,
                          std::function<void(const std::string&)> assign, const std::string& shown,
                          const std::string& help);
// Two numbers separated by `separator` ("1,1", "4x4").
CLI::Option* pairOption(CLI::App& app, const std::string& name, std::pair<double, double>& target,
                        char separator, const std::string& type, const std::string& help);
CLI::Option* flag(CLI::App& app, const std::string& name, bool& target, const std::string& help);

// Positional arguments, required unless `optional`.
CLI::Option* positional(CLI::App& app, const std::string& name, std::string& target,
                        const std::string& help, bool optional = false);
CLI::Option* positional(CLI::App& app, const std::string& name, std::vector<std::string>& target,
                        const std::string& help);

}  // namespace rearrange::cli
