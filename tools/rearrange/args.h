#pragma once
// Command-line parsing for the rearrange subcommands: declared flags only, values checked for
// type, and every problem an InputError naming the flag (exit code 2).
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace rearrange::cli {

class Args {
 public:
  // `valued` flags take a value ("--seed 3" or "--seed=3"); `switches` take none.
  // `repeatable` valued flags may appear several times (e.g. --option).
  Args(const std::vector<std::string>& argv, const std::vector<std::string>& valued,
       const std::vector<std::string>& switches = {}, const std::vector<std::string>& repeatable = {});

  bool help() const { return help_; }
  const std::vector<std::string>& positional() const { return positional_; }
  // Throws InputError unless there are between min and max positional arguments.
  void requirePositional(std::size_t min, std::size_t max, const std::string& usage) const;

  bool has(const std::string& flag) const { return values_.count(flag) != 0; }
  bool flag(const std::string& name) const { return switches_.count(name) != 0; }
  std::optional<std::string> text(const std::string& flag) const;
  std::vector<std::string> all(const std::string& flag) const;

  std::string text(const std::string& flag, const std::string& fallback) const;
  double number(const std::string& flag, double fallback) const;
  std::int64_t integer(const std::string& flag, std::int64_t fallback) const;
  std::uint64_t seed(const std::string& flag, std::uint64_t fallback) const;
  // "W,H" or "RxC" pairs.
  std::pair<double, double> pair(const std::string& flag, std::pair<double, double> fallback,
                                 char separator) const;

 private:
  bool help_ = false;
  std::vector<std::string> positional_;
  std::map<std::string, std::vector<std::string>> values_;
  std::map<std::string, bool> switches_;
};

}  // namespace rearrange::cli
