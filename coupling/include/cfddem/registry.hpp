// Models selected by name: a table of factories, and an error that lists the valid
// names when a case asks for one that is not there.
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>

namespace cfddem {

template <class Product, class... Args>
class Registry {
 public:
  using Factory = std::function<std::unique_ptr<Product>(Args...)>;
  Registry(std::string kind, std::map<std::string, Factory> factories)
      : kind_(std::move(kind)), factories_(std::move(factories)) {}

  std::vector<std::string> names() const {
    std::vector<std::string> out;
    for (const auto& kv : factories_) out.push_back(kv.first);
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

}  // namespace cfddem
