#include "rearrange/common/options.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include "rearrange/common/input_error.h"

namespace rearrange {

const char* optionTypeName(OptionType type) {
  switch (type) {
    case OptionType::kBool: return "bool";
    case OptionType::kInt: return "int";
    case OptionType::kDouble: return "double";
    case OptionType::kString: return "string";
  }
  return "?";
}

OptionValue parseOptionValue(OptionType type, const std::string& text, const std::string& what) {
  const auto bad = [&](const char* expected) -> OptionValue {
    throw InputError(what + ": must be " + expected + ", got '" + text + "'");
  };
  switch (type) {
    case OptionType::kBool:
      if (text == "true" || text == "1" || text == "on") return true;
      if (text == "false" || text == "0" || text == "off") return false;
      return bad("true or false");
    case OptionType::kInt: {
      if (text.empty()) return bad("an integer");
      char* end = nullptr;
      errno = 0;
      const long long v = std::strtoll(text.c_str(), &end, 10);
      if (errno != 0 || *end != '\0') return bad("an integer");
      return static_cast<std::int64_t>(v);
    }
    case OptionType::kDouble: {
      if (text.empty()) return bad("a number");
      char* end = nullptr;
      errno = 0;
      const double v = std::strtod(text.c_str(), &end);
      if (errno != 0 || *end != '\0' || !std::isfinite(v)) return bad("a finite number");
      return v;
    }
    case OptionType::kString: return text;
  }
  return bad("valid");
}

std::string optionValueText(const OptionValue& value) {
  struct Visitor {
    std::string operator()(bool b) const { return b ? "true" : "false"; }
    std::string operator()(std::int64_t i) const { return std::to_string(i); }
    std::string operator()(double d) const {
      std::ostringstream ss;
      ss.precision(17);
      ss << d;
      return ss.str();
    }
    std::string operator()(const std::string& s) const { return s; }
  };
  return std::visit(Visitor{}, value);
}

OptionSpec profileOptionSpec() {
  return {kProfileOption, OptionType::kString, kDefaultProfile,
          "paper: the method as its paper describes it; default: with this testbed's improvements "
          "(docs/planners.md)"};
}

std::vector<OptionSpec> withProfile(std::vector<OptionSpec> specs) {
  specs.push_back(profileOptionSpec());
  return specs;
}

namespace {

const OptionSpec* findSpec(const std::vector<OptionSpec>& specs, const std::string& name) {
  for (const auto& s : specs)
    if (s.name == name) return &s;
  return nullptr;
}

// The profile the overrides ask for (the last one given; "default" without one); throws
// InputError naming `profile` for any other value.
std::string requestedProfile(const std::vector<std::string>& overrides) {
  std::string profile = kDefaultProfile;
  const std::string prefix = std::string(kProfileOption) + "=";
  for (const auto& kv : overrides)
    if (kv.rfind(prefix, 0) == 0) profile = kv.substr(prefix.size());
  if (profile != kPaperProfile && profile != kDefaultProfile)
    throw InputError(std::string("--option ") + kProfileOption + ": must be " + kPaperProfile +
                     " or " + kDefaultProfile + ", got '" + profile + "'");
  return profile;
}

}  // namespace

PlannerOptions PlannerOptions::fromText(const std::vector<OptionSpec>& specs,
                                        const std::vector<std::string>& overrides,
                                        const std::string& planner_name) {
  PlannerOptions out;
  for (const auto& spec : specs)
    out.values_[spec.name] = parseOptionValue(spec.type, spec.default_value,
                                              planner_name + " option " + spec.name + " default");
  // the profile sets the defaults it governs first, so explicit overrides win over it
  if (findSpec(specs, kProfileOption) && requestedProfile(overrides) == kPaperProfile)
    for (const auto& spec : specs)
      if (!spec.paper_value.empty())
        out.values_[spec.name] = parseOptionValue(
            spec.type, spec.paper_value, planner_name + " option " + spec.name + " paper value");
  for (const auto& kv : overrides) {
    const auto eq = kv.find('=');
    if (eq == std::string::npos || eq == 0)
      throw InputError("--option: must be NAME=VALUE, got '" + kv + "'");
    const std::string name = kv.substr(0, eq);
    const OptionSpec* spec = findSpec(specs, name);
    if (!spec) {
      std::string known;
      for (const auto& s : specs) known += (known.empty() ? "" : ", ") + s.name;
      throw InputError("--option " + name + ": unknown option for planner " + planner_name +
                       " (known: " + (known.empty() ? "none" : known) + ")");
    }
    out.values_[name] = parseOptionValue(spec->type, kv.substr(eq + 1), "--option " + name);
  }
  return out;
}

const OptionValue& PlannerOptions::get(const std::string& name) const {
  auto it = values_.find(name);
  if (it == values_.end()) throw std::logic_error("planner option '" + name + "' is not declared");
  return it->second;
}

bool PlannerOptions::getBool(const std::string& name) const { return std::get<bool>(get(name)); }
std::int64_t PlannerOptions::getInt(const std::string& name) const {
  return std::get<std::int64_t>(get(name));
}
double PlannerOptions::getDouble(const std::string& name) const {
  const OptionValue& v = get(name);
  if (const auto* i = std::get_if<std::int64_t>(&v)) return static_cast<double>(*i);
  return std::get<double>(v);
}
const std::string& PlannerOptions::getString(const std::string& name) const {
  return std::get<std::string>(get(name));
}

}  // namespace rearrange
