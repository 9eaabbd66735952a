// What is selected by name: a table of entries, and an error that lists the valid names
// when a case asks for one that is not there. Each entry adds itself from its own file
// with a static Registration (as LAMMPS registers its styles).
#pragma once

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <functional>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace cfddem {

// Entries by name, each added from its own file: models, stage sections, case rules.
template <class Value>
class Table {
 public:
  using Entry = Value;
  explicit Table(std::string kind) : kind_(std::move(kind)) {}

  // Throws on a name taken twice (two files registering the same entry).
  void add(const std::string& name, Entry entry) {
    if (!entries_.emplace(name, std::move(entry)).second)
      throw std::logic_error(fmt::format("{} '{}' registered twice", kind_, name));
  }

  std::vector<std::string> names() const {
    std::vector<std::string> out;
    for (const auto& kv : entries_) out.push_back(kv.first);
    return out;
  }

  // nullptr for a name not registered.
  const Entry* find(const std::string& name) const {
    const auto it = entries_.find(name);
    return it == entries_.end() ? nullptr : &it->second;
  }

  // Throws std::invalid_argument listing the valid names for one not registered.
  const Entry& at(const std::string& name) const {
    if (const Entry* entry = find(name)) return *entry;
    throw std::invalid_argument(fmt::format("unknown {} '{}' (valid: {})", kind_, name, fmt::join(names(), ", ")));
  }

  // In name order.
  const std::map<std::string, Entry>& entries() const { return entries_; }

 private:
  std::string kind_;
  std::map<std::string, Entry> entries_;
};

// Models made by name from factories.
template <class Product, class... Args>
class Registry : public Table<std::function<std::unique_ptr<Product>(Args...)>> {
 public:
  using Factory = std::function<std::unique_ptr<Product>(Args...)>;
  using Table<Factory>::Table;

  // Every model's product with its name, in name order, leaving out those whose factory
  // declines (nullptr).
  std::vector<std::pair<std::string, std::unique_ptr<Product>>> make_all(Args... args) const {
    std::vector<std::pair<std::string, std::unique_ptr<Product>>> out;
    for (const auto& [name, factory] : this->entries())
      if (auto p = factory(args...)) out.emplace_back(name, std::move(p));
    return out;
  }

  std::unique_ptr<Product> make(const std::string& name, Args... args) const { return this->at(name)(args...); }
};

// A model's own parameters from its case sub-dictionary: the model asks for each by
// name with its default; what it asked for, with the values used, goes back into the
// resolved case, and a key it never asked for is an error.
class ModelParameters {
 public:
  explicit ModelParameters(std::map<std::string, double> given = {}) : given_(std::move(given)) {}
  double number(const std::string& key, double fallback) {
    const auto it = given_.find(key);
    return used_[key] = it == given_.end() ? fallback : it->second;
  }
  const std::map<std::string, double>& used() const { return used_; }
  // Throws std::invalid_argument on a given key the model did not ask for.
  void check_all_used(const std::string& model) const {
    for (const auto& [key, value] : given_)
      if (!used_.count(key)) {
        std::vector<std::string> known;
        for (const auto& kv : used_) known.push_back(kv.first);
        throw std::invalid_argument(fmt::format("{} has no parameter '{}' (its parameters: {})", model, key,
                                                known.empty() ? "none" : fmt::format("{}", fmt::join(known, ", "))));
      }
  }

 private:
  std::map<std::string, double> given_, used_;
};

// `static const Registration<T> r{table(), "name", entry};` in the entry's own file, the
// one way anything registers (a model's factory, a stage section, a case rule).
template <class T>
struct Registration {
  Registration(T& table, const std::string& name, typename T::Entry entry) { table.add(name, std::move(entry)); }
};

}  // namespace cfddem
