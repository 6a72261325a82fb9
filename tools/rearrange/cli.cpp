#include "cli.h"

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <regex>
#include <sstream>

#include "rearrange/common/file_io.h"

namespace rearrange::cli {
namespace {

// --- strict values ---

// Plain decimal notation only: strtod alone would also take "0x10", "inf" and "nan". A value
// too small to represent becomes 0 or a denormal, which is what was written, not an error.
std::optional<double> decimal(const std::string& text) {
  static const std::regex pattern(R"([+-]?([0-9]+\.?[0-9]*|\.[0-9]+)([eE][+-]?[0-9]+)?)");
  if (!std::regex_match(text, pattern)) return std::nullopt;
  const double v = std::strtod(text.c_str(), nullptr);
  if (!std::isfinite(v)) return std::nullopt;
  return v;
}

// Each returns the problem with `text` ("" when there is none), said after "FLAG: ".
using Problem = std::function<std::string(const std::string&)>;

std::string numberProblem(const std::string& t) {
  return decimal(t) ? "" : "must be a finite number in decimal notation, got '" + t + "'";
}

std::string integerProblem(const std::string& t) {
  char* end = nullptr;
  errno = 0;
  std::strtoll(t.c_str(), &end, 10);
  if (std::isspace(static_cast<unsigned char>(t[0])) || *end != '\0')
    return "must be an integer, got '" + t + "'";
  if (errno == ERANGE) return "must be an integer from -2^63 to 2^63 - 1, got '" + t + "'";
  return "";
}

std::string intProblem(const std::string& t) {
  if (std::string p = integerProblem(t); !p.empty()) return p;
  const long long v = std::strtoll(t.c_str(), nullptr, 10);
  if (v < -2147483648LL || v > 2147483647LL)
    return "must be an integer from -2^31 to 2^31 - 1, got '" + t + "'";
  return "";
}

std::string seedProblem(const std::string& t) {
  char* end = nullptr;
  errno = 0;
  std::strtoull(t.c_str(), &end, 10);
  if (!std::isdigit(static_cast<unsigned char>(t[0])) || *end != '\0')
    return "must be a non-negative integer, got '" + t + "'";
  if (errno == ERANGE) return "is out of range (at most 2^64 - 1), got '" + t + "'";
  return "";
}

std::optional<std::pair<double, double>> pairOf(const std::string& t, char separator) {
  const auto pos = t.find(separator);
  if (pos == std::string::npos) return std::nullopt;
  const auto a = decimal(t.substr(0, pos)), b = decimal(t.substr(pos + 1));
  if (!a || !b) return std::nullopt;
  return std::make_pair(*a, *b);
}

std::string show(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

// A valued option: one value per occurrence, never empty, checked by `problem` before `assign`
// sees it; `shown` gives the default its help shows ("" for none).
CLI::Option* valued(CLI::App& app, const std::string& name, const std::string& type,
                    const std::string& help, Problem problem,
                    std::function<void(const std::string&)> assign, std::function<std::string()> shown,
                    bool repeatable = false) {
  const auto take = [name, assign, repeatable](const CLI::results_t& values) {
    if (values.size() > 1 && !repeatable) throw CLI::ValidationError(name, "given more than once");
    for (const std::string& v : values) assign(v);
    return true;
  };
  CLI::Option* o = app.add_option(name, take, help, true, std::move(shown));
  o->type_name(type)->type_size(1)->expected(1)->allow_extra_args(false);
  o->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  o->check(CLI::Validator(
      [problem](std::string& v) -> std::string {
        if (v.empty()) return "must not be empty";
        return problem ? problem(v) : "";
      },
      ""));
  return o;
}

// --- help ---

// Option lines as "--time-limit SEC   what it is (> 0; default 10)": the type alone beside the
// name, its checks and default after the description, wrapped to 100 columns; subcommands that
// group others list those too.
class HelpFormatter : public CLI::Formatter {
 public:
  HelpFormatter() {
    label("Usage", "usage");
    column_width(30);
  }

  std::string make_option_opts(const CLI::Option* o) const override {
    if (o->get_type_size() == 0) return "";
    const std::string type = o->get_type_name();
    return type.empty() ? "" : " " + type.substr(0, type.find(':'));
  }

  std::string make_option_desc(const CLI::Option* o) const override {
    std::vector<std::string> notes;
    const std::string type = o->get_type_name();
    for (auto pos = type.find(':'); pos != std::string::npos;) {
      const auto next = type.find(':', pos + 1);
      notes.push_back(type.substr(pos + 1, next == std::string::npos ? next : next - pos - 1));
      pos = next;
    }
    if (o->get_required() && !o->get_positional()) notes.push_back("required");
    else if (!o->get_default_str().empty()) notes.push_back("default " + o->get_default_str());
    std::string desc = wrap(o->get_description());
    if (notes.empty()) return desc;
    // the notes stay whole: on the description's last line when they fit, else on one of their own
    const std::string said = "(" + CLI::detail::join(notes, "; ") + ")";
    const std::size_t last = desc.size() - (desc.rfind('\n') == std::string::npos ? 0 : desc.rfind('\n') + 1);
    if (desc.empty()) return said;
    return desc + (last + 1 + said.size() <= 100 - column_width_ ? " " : "\n") + said;
  }

  std::string make_subcommand(const CLI::App* sub) const override {
    std::string out = CLI::Formatter::make_subcommand(sub);
    for (const CLI::App* s : sub->get_subcommands({})) {
      std::ostringstream line;
      CLI::detail::format_help(line, sub->get_name() + " " + s->get_name(), wrap(s->get_description()),
                               column_width_);
      out += line.str();
    }
    return out;
  }

 private:
  // Breaks at spaces so that lines after the option column stay within 100 columns.
  std::string wrap(const std::string& text) const {
    const std::size_t width = 100 - column_width_;
    std::string out, word;
    std::size_t line = 0;
    std::istringstream words(text);
    while (words >> word) {
      if (line > 0 && line + 1 + word.size() > width) {
        out += "\n";
        line = 0;
      } else if (line > 0) {
        out += " ";
        ++line;
      }
      out += word;
      line += word.size();
    }
    return out;
  }
};

const CLI::App& chosen(const CLI::App& app) {
  const auto subs = app.get_subcommands();
  return subs.empty() ? app : chosen(*subs.front());
}

std::string names(const CLI::App& app) {
  std::vector<std::string> n;
  for (const CLI::App* s : app.get_subcommands({})) n.push_back(s->get_name());
  return CLI::detail::join(n, ", ");
}

// Before any work: an output must not be one of the command's inputs (positionals, or files
// named by other options).
void refuseOutputOverInputs(const CLI::App& leaf) {
  const CLI::Option* out = leaf.get_option_no_throw("-o");
  if (out == nullptr || out->count() == 0) return;
  std::vector<std::string> inputs;
  for (const CLI::Option* o : leaf.get_options())
    if (o != out && o->get_type_size() != 0 && o->count() > 0)
      inputs.insert(inputs.end(), o->results().begin(), o->results().end());
  refuseOutputOverInput("-o", out->results().back(), inputs);
}

}  // namespace

Commands::Commands(const std::string& description, const std::string& version)
    : root_(description, "rearrange") {
  root_.formatter(std::make_shared<HelpFormatter>());
  root_.set_version_flag("--version", version, "print the version and the commit built from");
  root_.set_help_flag("-h,--help", "print this help and exit");
  root_.require_subcommand(1, 1);
}

CLI::App& Commands::add(CLI::App& parent, const std::string& name, const std::string& summary,
                        const std::string& footer, Action action) {
  CLI::App* c = parent.add_subcommand(name, summary);
  c->footer(footer);
  if (action) actions_[c] = std::move(action);
  else c->require_subcommand(1, 1);
  return *c;
}

std::string commandPath(const CLI::App& app) {
  return app.get_parent() == nullptr ? app.get_name() : commandPath(*app.get_parent()) + " " + app.get_name();
}

std::string usageLine(const CLI::App& app) {
  const auto formatter = std::dynamic_pointer_cast<CLI::Formatter>(app.get_formatter());
  std::string u = formatter ? formatter->make_usage(&app, commandPath(app)) : "usage: " + commandPath(app);
  while (!u.empty() && u.back() == '\n') u.pop_back();
  return u;
}

int Commands::fail(const CLI::App& leaf, const std::string& message) const {
  std::cerr << commandPath(leaf) << ": " << message << "\n";
  return 2;
}

std::string Commands::describe(const CLI::ParseError& e, const CLI::App& leaf) const {
  const std::vector<std::string> rest = root_.remaining(true);
  if (dynamic_cast<const CLI::RequiredError*>(&e)) {
    if (leaf.get_require_subcommand_min() > 0 && leaf.get_subcommands().empty()) {
      const std::string kind = leaf.get_parent() == nullptr ? "command" : "subcommand";
      if (!rest.empty()) return "unknown " + kind + " '" + rest.front() + "' (" + names(leaf) + ")";
      return "a " + kind + " is required: " + names(leaf) + " (see --help)";
    }
    for (const CLI::Option* o : leaf.get_options())
      if (o->get_required() && o->count() == 0) {
        if (o->get_positional())
          return usageLine(leaf) + " (" + o->get_name(true) + " is missing; see --help)";
        const std::string type = o->get_type_name();
        return o->get_name() + ": is required (" + o->get_name() + " " + type.substr(0, type.find(':')) +
               "; see --help)";
      }
  }
  if (dynamic_cast<const CLI::ExtrasError*>(&e) && !rest.empty()) {
    for (const std::string& r : rest)
      if (r.size() > 1 && r[0] == '-' && !decimal(r))
        return r.substr(0, r.find('=')) + ": unknown option (see --help)";
    return usageLine(leaf) + " (unexpected argument '" + rest.front() + "'; see --help)";
  }
  if (dynamic_cast<const CLI::ArgumentMismatch*>(&e)) {
    const std::string what = e.what();
    return what.substr(0, what.find(':')) + ": missing value";
  }
  return e.what();
}

int Commands::run(int argc, const char* const* argv) {
  if (argc < 2) {
    std::cerr << root_.help();
    return 2;
  }
  if (std::string(argv[1]) == "help") {
    std::cout << root_.help();
    return 0;
  }
  try {
    root_.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    std::cout << root_.help();
    return 0;
  } catch (const CLI::CallForVersion& e) {
    std::cout << e.what() << "\n";
    return 0;
  } catch (const CLI::ParseError& e) {
    return fail(chosen(root_), describe(e, chosen(root_)));
  } catch (const InputError& e) {
    return fail(chosen(root_), e.what());
  }
  const CLI::App& leaf = chosen(root_);
  try {
    refuseOutputOverInputs(leaf);
    return actions_.at(&leaf)();
  } catch (const UsageError& e) {
    return fail(leaf, usageLine(leaf) + " (" + e.what() + "; see --help)");
  } catch (const InputError& e) {
    return fail(leaf, e.what());
  } catch (const std::exception& e) {
    std::cerr << commandPath(leaf) << ": internal error: " << e.what() << "\n";
    return 3;
  }
}

// --- checks ---

CLI::Validator numberCheck(const std::string& shown, const std::string& must_be,
                           std::function<bool(double)> ok) {
  return CLI::Validator(
      [must_be, ok](std::string& t) -> std::string {
        const auto v = decimal(t);
        return v && ok(*v) ? "" : "must be " + must_be + ", got " + t;
      },
      shown);
}

CLI::Validator positive() {
  return numberCheck("> 0", "positive", [](double v) { return v > 0; });
}

CLI::Validator positiveInteger() {
  return numberCheck(">= 1", "a positive integer", [](double v) { return v >= 1; });
}

CLI::Validator nonNegative() {
  return numberCheck(">= 0", "non-negative", [](double v) { return v >= 0; });
}

CLI::Validator closedRange(double lo, double hi, const std::string& unit) {
  const std::string range = "[" + show(lo) + ", " + show(hi) + "]" + (unit.empty() ? "" : " " + unit);
  return numberCheck(range, "in " + range, [lo, hi](double v) { return v >= lo && v <= hi; });
}

CLI::Validator halfOpenRange(double lo, double hi, const std::string& unit) {
  const std::string range = "(" + show(lo) + ", " + show(hi) + "]" + (unit.empty() ? "" : " " + unit);
  return numberCheck(range, "in " + range, [lo, hi](double v) { return v > lo && v <= hi; });
}

CLI::Validator oneOf(const std::vector<std::string>& choices) {
  std::string said = choices.front();
  for (std::size_t i = 1; i < choices.size(); ++i)
    said += (i + 1 == choices.size() ? " or " : ", ") + choices[i];
  return CLI::Validator(
      [choices, said](std::string& t) -> std::string {
        for (const std::string& c : choices)
          if (t == c) return "";
        return "must be " + said + ", got '" + t + "'";
      },
      CLI::detail::join(choices, "|"));
}

// --- options ---

CLI::Option* option(CLI::App& app, const std::string& name, double& target, const std::string& type,
                    const std::string& help) {
  return valued(
      app, name, type, help, numberProblem, [&target](const std::string& t) { target = *decimal(t); },
      [&target] { return show(target); });
}

CLI::Option* option(CLI::App& app, const std::string& name, std::optional<double>& target,
                    const std::string& type, const std::string& help) {
  return valued(
      app, name, type, help, numberProblem, [&target](const std::string& t) { target = *decimal(t); },
      [&target] { return target ? show(*target) : ""; });
}

CLI::Option* option(CLI::App& app, const std::string& name, int& target, const std::string& type,
                    const std::string& help) {
  return valued(
      app, name, type, help, intProblem,
      [&target](const std::string& t) { target = static_cast<int>(std::strtoll(t.c_str(), nullptr, 10)); },
      [&target] { return std::to_string(target); });
}

CLI::Option* option(CLI::App& app, const std::string& name, std::int64_t& target,
                    const std::string& type, const std::string& help) {
  return valued(
      app, name, type, help, integerProblem,
      [&target](const std::string& t) { target = std::strtoll(t.c_str(), nullptr, 10); },
      [&target] { return std::to_string(target); });
}

CLI::Option* option(CLI::App& app, const std::string& name, std::optional<std::int64_t>& target,
                    const std::string& type, const std::string& help) {
  return valued(
      app, name, type, help, integerProblem,
      [&target](const std::string& t) { target = std::strtoll(t.c_str(), nullptr, 10); },
      [&target] { return target ? std::to_string(*target) : ""; });
}

CLI::Option* option(CLI::App& app, const std::string& name, std::uint64_t& target,
                    const std::string& type, const std::string& help) {
  return valued(
      app, name, type, help, seedProblem,
      [&target](const std::string& t) { target = std::strtoull(t.c_str(), nullptr, 10); },
      [&target] { return std::to_string(target); });
}

CLI::Option* option(CLI::App& app, const std::string& name, std::string& target,
                    const std::string& type, const std::string& help) {
  return valued(
      app, name, type, help, {}, [&target](const std::string& t) { target = t; },
      [&target] { return target; });
}

CLI::Option* choiceOption(CLI::App& app, const std::string& name,
                          const std::vector<std::string>& choices,
                          std::function<void(const std::string&)> assign, const std::string& shown,
                          const std::string& help) {
  return valued(app, name, CLI::detail::join(choices, "|"), help, {}, std::move(assign),
                [shown] { return shown; })
      ->check(oneOf(choices));
}

CLI::Option* option(CLI::App& app, const std::string& name, std::optional<std::string>& target,
                    const std::string& type, const std::string& help) {
  return valued(
      app, name, type, help, {}, [&target](const std::string& t) { target = t; },
      [&target] { return target.value_or(""); });
}

CLI::Option* option(CLI::App& app, const std::string& name, std::vector<std::string>& target,
                    const std::string& type, const std::string& help) {
  return valued(
      app, name, type, help, {}, [&target](const std::string& t) { target.push_back(t); },
      [] { return ""; }, true);
}

CLI::Option* pairOption(CLI::App& app, const std::string& name, std::pair<double, double>& target,
                        char separator, const std::string& type, const std::string& help) {
  const Problem problem = [separator](const std::string& t) -> std::string {
    if (pairOf(t, separator)) return "";
    return "must be two numbers separated by '" + std::string(1, separator) + "', got '" + t + "'";
  };
  return valued(
      app, name, type, help, problem, [&target, separator](const std::string& t) { target = *pairOf(t, separator); },
      [&target, separator] { return show(target.first) + separator + show(target.second); });
}

CLI::Option* flag(CLI::App& app, const std::string& name, bool& target, const std::string& help) {
  return app.add_flag(name, target, help);
}

CLI::Option* positional(CLI::App& app, const std::string& name, std::string& target,
                        const std::string& help, bool optional) {
  CLI::Option* o = app.add_option(name, target, help)->type_name("");
  return optional ? o : o->required();
}

CLI::Option* positional(CLI::App& app, const std::string& name, std::vector<std::string>& target,
                        const std::string& help) {
  return app.add_option(name, target, help)->type_name("")->required();
}

}  // namespace rearrange::cli
