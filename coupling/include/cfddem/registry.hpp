// Models selected by name: a table of factories, and an error that lists the valid
// names when a case asks for one that is not there. A model adds itself from its own
// file with a static Registration (as LAMMPS registers its styles).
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

template <class Product, class... Args>
class Registry {
 public:
  using Factory = std::function<std::unique_ptr<Product>(Args...)>;
  Registry(std::string kind, std::map<std::string, Factory> factories = {})
      : kind_(std::move(kind)), factories_(std::move(factories)) {}

  // Throws on a name taken twice (two files registering the same model).
  void add(const std::string& name, Factory factory) {
    if (!factories_.emplace(name, std::move(factory)).second)
      throw std::logic_error(fmt::format("{} '{}' registered twice", kind_, name));
  }

  std::vector<std::string> names() const {
    std::vector<std::string> out;
    for (const auto& kv : factories_) out.push_back(kv.first);
    return out;
  }

  // Every model's product with its name, in name order, leaving out those whose factory
  // declines (nullptr).
  std::vector<std::pair<std::string, std::unique_ptr<Product>>> make_all(Args... args) const {
    std::vector<std::pair<std::string, std::unique_ptr<Product>>> out;
    for (const auto& [name, factory] : factories_)
      if (auto p = factory(args...)) out.emplace_back(name, std::move(p));
    return out;
  }

  std::unique_ptr<Product> make(const std::string& name, Args... args) const {
    const auto it = factories_.find(name);
    if (it == factories_.end())
      throw std::invalid_argument(fmt::format("unknown {} '{}' (valid: {})", kind_, name, fmt::join(names(), ", ")));
    return it->second(args...);
  }

 private:
  std::string kind_;
  std::map<std::string, Factory> factories_;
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

// `static const Registration<R> r{registry(), "name", factory};` in a model's own file.
template <class R>
struct Registration {
  Registration(R& registry, const std::string& name, typename R::Factory factory) {
    registry.add(name, std::move(factory));
  }
};

}  // namespace cfddem
