#pragma once
// A registry maps planner names to factories with typed options. One registry per problem
// family (tabletop, lattice); each family builds its registry of built-in planners in one
// function, and a program adds its own planners with the family's registerPlanner(), after
// which they are listed, created, benchmarked and re-checked like the built-in ones.
// Registration is meant for start-up: it is not synchronised with lookups on other threads.
#include <algorithm>
#include <deque>
#include <stdexcept>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "rearrange/common/input_error.h"
#include "rearrange/common/options.h"

namespace rearrange {

template <typename PlannerT>
class Registry {
 public:
  using Factory = std::function<std::unique_ptr<PlannerT>(const PlannerOptions&)>;
  struct Entry {
    std::string name;
    std::string summary;
    std::vector<OptionSpec> options;
    Factory factory;
  };

  // Throws std::invalid_argument for an empty or taken name, a name with spaces, '=' or '/'
  // (it appears in option flags and log keys), or no factory.
  void add(Entry entry) {
    if (entry.name.empty() || entry.name.find_first_of(" \t=/") != std::string::npos)
      throw std::invalid_argument("planner name '" + entry.name + "': must be non-empty, without spaces, '=' or '/'");
    if (find(entry.name)) throw std::invalid_argument("planner name '" + entry.name + "': is already registered");
    if (!entry.factory) throw std::invalid_argument("planner '" + entry.name + "': needs a factory");
    entries_.push_back(std::move(entry));
  }
  // Entries never move once added (a deque), so references stay valid as planners are added.
  const std::deque<Entry>& entries() const { return entries_; }

  const Entry* find(const std::string& name) const {
    auto it = std::find_if(entries_.begin(), entries_.end(),
                           [&](const Entry& e) { return e.name == name; });
    return it == entries_.end() ? nullptr : &*it;
  }

  std::vector<std::string> names() const {
    std::vector<std::string> out;
    for (const auto& e : entries_) out.push_back(e.name);
    return out;
  }

  // Throws InputError("--planner: unknown planner 'x' (known: a, b)") for unknown names.
  const Entry& get(const std::string& name) const {
    if (const Entry* e = find(name)) return *e;
    std::string known;
    for (const auto& e : entries_) known += (known.empty() ? "" : ", ") + e.name;
    throw InputError("--planner: unknown planner '" + name + "' (known: " +
                     (known.empty() ? "none" : known) + ")");
  }

  std::unique_ptr<PlannerT> create(const std::string& name,
                                   const std::vector<std::string>& overrides = {}) const {
    const Entry& e = get(name);
    const PlannerOptions options = PlannerOptions::fromText(e.options, overrides, name);
    std::unique_ptr<PlannerT> planner = e.factory(options);
    if (planner && options.has(kProfileOption)) planner->setProfile(options.getString(kProfileOption));
    return planner;
  }

 private:
  std::deque<Entry> entries_;
};

}  // namespace rearrange
