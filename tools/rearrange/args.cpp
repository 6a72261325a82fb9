#include "args.h"

#include <algorithm>
#include <cerrno>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <regex>

#include "rearrange/common/file_io.h"
#include "rearrange/common/input_error.h"

namespace rearrange::cli {
namespace {

// Plain decimal notation only: strtod alone would also take "0x10", "inf" and "nan".
bool isDecimal(const std::string& text) {
  static const std::regex decimal(R"([+-]?([0-9]+\.?[0-9]*|\.[0-9]+)([eE][+-]?[0-9]+)?)");
  return std::regex_match(text, decimal);
}

// A decimal number in double range; a value too small to represent becomes 0 or a denormal,
// which is what was written, not an error.
bool parseDecimal(const std::string& text, double& out) {
  if (!isDecimal(text)) return false;
  errno = 0;
  out = std::strtod(text.c_str(), nullptr);
  return std::isfinite(out);
}

}  // namespace

Args::Args(const std::vector<std::string>& argv, const std::vector<std::string>& valued,
           const std::vector<std::string>& switches, const std::vector<std::string>& repeatable) {
  const auto contains = [](const std::vector<std::string>& v, const std::string& s) {
    return std::find(v.begin(), v.end(), s) != v.end();
  };
  for (std::size_t i = 0; i < argv.size(); ++i) {
    const std::string& a = argv[i];
    if (a == "--help" || a == "-h") {
      help_ = true;
      continue;
    }
    if (a.size() < 2 || a[0] != '-' || a == "-") {
      positional_.push_back(a);
      continue;
    }
    std::string name = a, value;
    bool inline_value = false;
    if (const auto eq = a.find('='); eq != std::string::npos && a.rfind("--", 0) == 0) {
      name = a.substr(0, eq);
      value = a.substr(eq + 1);
      inline_value = true;
    }
    if (contains(switches, name)) {
      if (inline_value) throw InputError(name + ": takes no value");
      switches_[name] = true;
      continue;
    }
    if (!contains(valued, name)) throw InputError(name + ": unknown option (see --help)");
    if (!inline_value) {
      if (i + 1 >= argv.size()) throw InputError(name + ": missing value");
      value = argv[++i];
    }
    if (value.empty()) throw InputError(name + ": must not be empty");
    auto& slot = values_[name];
    if (!slot.empty() && !contains(repeatable, name)) throw InputError(name + ": given more than once");
    slot.push_back(value);
  }
  // Before any work: an output must not be one of the command's inputs (positional files, or
  // files named by other flags).
  if (const auto out = text("-o")) {
    std::vector<std::string> inputs = positional_;
    for (const auto& [flag, vals] : values_)
      if (flag != "-o") inputs.insert(inputs.end(), vals.begin(), vals.end());
    refuseOutputOverInput("-o", *out, inputs);
  }
}

void Args::requirePositional(std::size_t min, std::size_t max, const std::string& usage) const {
  if (positional_.size() < min || positional_.size() > max)
    throw InputError("usage: " + usage);
}

std::optional<std::string> Args::text(const std::string& flag) const {
  auto it = values_.find(flag);
  if (it == values_.end()) return std::nullopt;
  return it->second.back();
}

std::vector<std::string> Args::all(const std::string& flag) const {
  auto it = values_.find(flag);
  return it == values_.end() ? std::vector<std::string>{} : it->second;
}

std::string Args::text(const std::string& flag, const std::string& fallback) const {
  return text(flag).value_or(fallback);
}

double Args::number(const std::string& flag, double fallback) const {
  const auto t = text(flag);
  if (!t) return fallback;
  double v = 0;
  if (!parseDecimal(*t, v))
    throw InputError(flag + ": must be a finite number in decimal notation, got '" + *t + "'");
  return v;
}

std::int64_t Args::integer(const std::string& flag, std::int64_t fallback) const {
  const auto t = text(flag);
  if (!t) return fallback;
  char* end = nullptr;
  errno = 0;
  const long long v = std::strtoll(t->c_str(), &end, 10);
  if (t->empty() || std::isspace(static_cast<unsigned char>((*t)[0])) || *end != '\0')
    throw InputError(flag + ": must be an integer, got '" + *t + "'");
  if (errno == ERANGE) throw InputError(flag + ": must be an integer from -2^63 to 2^63 - 1, got '" + *t + "'");
  return v;
}

std::uint64_t Args::seed(const std::string& flag, std::uint64_t fallback) const {
  const auto t = text(flag);
  if (!t) return fallback;
  char* end = nullptr;
  errno = 0;
  const unsigned long long v = std::strtoull(t->c_str(), &end, 10);
  if (t->empty() || !std::isdigit(static_cast<unsigned char>((*t)[0])) || *end != '\0')
    throw InputError(flag + ": must be a non-negative integer, got '" + *t + "'");
  if (errno == ERANGE) throw InputError(flag + ": is out of range (at most 2^64 - 1), got '" + *t + "'");
  return v;
}

std::pair<double, double> Args::pair(const std::string& flag, std::pair<double, double> fallback,
                                     char separator) const {
  const auto t = text(flag);
  if (!t) return fallback;
  const auto bad = [&]() -> std::pair<double, double> {
    throw InputError(flag + ": must be two numbers separated by '" + std::string(1, separator) +
                     "', got '" + *t + "'");
  };
  const auto pos = t->find(separator);
  if (pos == std::string::npos) return bad();
  const std::string a = t->substr(0, pos), b = t->substr(pos + 1);
  double x = 0, y = 0;
  if (!parseDecimal(a, x) || !parseDecimal(b, y)) return bad();
  return {x, y};
}

}  // namespace rearrange::cli
