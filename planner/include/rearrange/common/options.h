#pragma once
// Typed planner options: each planner declares its options (name, type, default, help) once;
// values come from the command line or experiment specs as text and are checked against the
// declaration, so a typo is an InputError rather than a silently ignored setting.
//
// Profiles: a planner that declares the `profile` option (profileOptionSpec()) takes
// `profile=paper` or `profile=default`. `paper` gives each option with a paper_value that value
// instead of its default, so the planner runs as its paper describes it; options given
// explicitly win over the profile, whatever their order.
#include <cstdint>
#include <map>
#include <string>
#include <variant>
#include <vector>

namespace rearrange {

enum class OptionType { kBool, kInt, kDouble, kString };
const char* optionTypeName(OptionType type);

struct OptionSpec {
  std::string name;
  OptionType type = OptionType::kInt;
  std::string default_value;  // as text, parsed like user input
  std::string help;
  // The value under profile=paper where the paper's method differs from the default (empty:
  // the same in both profiles).
  std::string paper_value = {};
};

inline constexpr const char* kProfileOption = "profile";
inline constexpr const char* kPaperProfile = "paper";
inline constexpr const char* kDefaultProfile = "default";
// {"profile", string, "default", ...}: appended to a planner's options by withProfile().
OptionSpec profileOptionSpec();
std::vector<OptionSpec> withProfile(std::vector<OptionSpec> specs);

using OptionValue = std::variant<bool, std::int64_t, double, std::string>;

class PlannerOptions {
 public:
  PlannerOptions() = default;
  // Defaults from specs, then overrides "name=value" in order; throws InputError on unknown
  // names or unparsable values, naming the option.
  static PlannerOptions fromText(const std::vector<OptionSpec>& specs,
                                 const std::vector<std::string>& overrides,
                                 const std::string& planner_name);

  bool getBool(const std::string& name) const;
  std::int64_t getInt(const std::string& name) const;
  double getDouble(const std::string& name) const;
  const std::string& getString(const std::string& name) const;
  bool has(const std::string& name) const { return values_.count(name) != 0; }
  const std::map<std::string, OptionValue>& values() const { return values_; }
  void set(const std::string& name, OptionValue value) { values_[name] = std::move(value); }

 private:
  const OptionValue& get(const std::string& name) const;
  std::map<std::string, OptionValue> values_;
};

// Parses one value of the given type; throws InputError("WHAT: must be ..., got TEXT").
OptionValue parseOptionValue(OptionType type, const std::string& text, const std::string& what);
std::string optionValueText(const OptionValue& value);

}  // namespace rearrange
