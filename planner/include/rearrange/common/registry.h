#pragma once
// A registry maps planner names to factories with typed options. One registry per problem
// family (tabletop, lattice); each family builds its registry in one function, so adding a
// planner is one line there.
#include <algorithm>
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

  void add(Entry entry) { entries_.push_back(std::move(entry)); }
  const std::vector<Entry>& entries() const { return entries_; }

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
    return e.factory(PlannerOptions::fromText(e.options, overrides, name));
  }

 private:
  std::vector<Entry> entries_;
};

}  // namespace rearrange
