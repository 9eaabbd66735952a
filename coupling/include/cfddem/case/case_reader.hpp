// Reads one section of a case file: walks a YAML map, remembers which keys were read,
// writes defaults back into the tree (so the resolved case holds them) and reports a bad
// or unknown key with the file and the full key path. The case reader uses it, and so do
// the stage actions for their own stage sections.
#pragma once

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <set>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <yaml-cpp/yaml.h>

#include "cfddem/case/case.hpp"

namespace cfddem {

// Walks one YAML map, remembers which keys were read, writes defaults back into the
// tree and reports a bad or unknown key with the file and the full key path.
class CaseReader {
 public:
  CaseReader(YAML::Node node, std::string path, const std::string& file)
      : node_(node), path_(std::move(path)), file_(file) {
    if (!node_.IsMap()) fail_here("a mapping of keys");
  }

  template <class T>
  T required(const std::string& key, const char* expected) {
    if (!node_[key]) fail(key, expected, missing(key));
    return get<T>(key, expected);
  }

  template <class T>
  T optional(const std::string& key, const T& fallback, const char* expected) {
    if (!node_[key]) node_[key] = fallback;
    return get<T>(key, expected);
  }

  double positive(const std::string& key, const char* expected) {
    const double v = required<double>(key, expected);
    if (!(v > 0)) fail(key, expected, fmt::format("{}", v));
    return v;
  }

  double positive(const std::string& key, double fallback, const char* expected) {
    const double v = optional<double>(key, fallback, expected);
    if (!(v > 0)) fail(key, expected, fmt::format("{}", v));
    return v;
  }

  std::string choice(const std::string& key, const std::string& fallback,
                     const std::vector<std::string>& allowed) {
    const std::string expected = fmt::format("one of {}", fmt::join(allowed, ", "));
    const auto v = optional<std::string>(key, fallback, expected.c_str());
    if (std::find(allowed.begin(), allowed.end(), v) == allowed.end()) fail(key, expected.c_str(), v);
    return v;
  }

  Vec3 vec3(const std::string& key, const char* expected) {
    const auto v = required<std::vector<double>>(key, expected);
    if (v.size() != 3) fail(key, expected, fmt::format("{} numbers", v.size()));
    return {v[0], v[1], v[2]};
  }

  Vec3 vec3(const std::string& key, const Vec3& fallback, const char* expected) {
    if (!node_[key]) node_[key] = std::vector<double>(fallback.begin(), fallback.end());
    return vec3(key, expected);
  }

  // A list of wall names (x_min, ..., z_max).
  std::vector<Face> faces(const std::string& key, const std::vector<std::string>& fallback) {
    const auto all = face_names();
    std::vector<Face> out;
    for (const auto& name : optional<std::vector<std::string>>(key, fallback, "a list of wall names")) {
      const auto face = face_from_name(name);
      if (!face) fail(key, fmt::format("wall names from {}", fmt::join(all, ", ")), name);
      out.push_back(*face);
    }
    return out;
  }

  Box box(const std::string& key) {
    CaseReader r = child(key);
    Box b{r.vec3("min", "three numbers [m]"), r.vec3("max", "three numbers [m]")};
    for (int a = 0; a < 3; ++a)
      if (!(b.max[a] > b.min[a])) r.fail("max", "each component larger than min", r.text("max"));
    r.done();
    return b;
  }

  Box box(const std::string& key, const Box& fallback) {
    if (!node_[key]) {
      node_[key]["min"] = std::vector<double>(fallback.min.begin(), fallback.min.end());
      node_[key]["max"] = std::vector<double>(fallback.max.begin(), fallback.max.end());
    }
    return box(key);
  }

  bool has(const std::string& key) const { return static_cast<bool>(node_[key]); }

  CaseReader child(const std::string& key) {
    if (!node_[key]) fail(key, "a mapping of keys", missing(key));
    used_.insert(key);
    return CaseReader(node_[key], join(key), file_);
  }

  CaseReader child_or_empty(const std::string& key) {
    if (!node_[key]) node_[key] = YAML::Node(YAML::NodeType::Map);
    return child(key);
  }

  std::vector<CaseReader> list(const std::string& key) {
    const YAML::Node seq = node_[key];
    if (!seq || !seq.IsSequence() || seq.size() == 0)
      fail(key, "a non-empty list", seq ? text(key) : missing(key));
    used_.insert(key);
    std::vector<CaseReader> items;
    for (std::size_t i = 0; i < seq.size(); ++i)
      items.emplace_back(seq[i], fmt::format("{}[{}]", join(key), i), file_);
    return items;
  }

  YAML::Node raw(const std::string& key) {
    used_.insert(key);
    return node_[key];
  }

  // Every key here but `except`, as numbers: a model's own parameters.
  std::map<std::string, double> numbers(const std::string& except) {
    std::map<std::string, double> out;
    for (const auto& kv : node_) {
      const auto key = kv.first.as<std::string>();
      if (key != except) out[key] = required<double>(key, "a number (a parameter of the model)");
    }
    return out;
  }

  // Writes `values` into this section (the model's parameters with their defaults).
  void set(const std::map<std::string, double>& values) {
    for (const auto& [key, value] : values) {
      node_[key] = YAML::Load(fmt::format("{}", value));  // 0.05, not 0.050000000000000003
      used_.insert(key);
    }
  }

  // Writes `value` as the key's value: the resolved form of what was read.
  void resolve(const std::string& key, const YAML::Node& value) {
    node_[key] = value;
    used_.insert(key);
  }

  // The keys read here so far, and those not read yet, in the file's order.
  std::vector<std::string> known() const { return {used_.begin(), used_.end()}; }

  std::vector<std::string> unread() const {
    std::vector<std::string> out;
    for (const auto& kv : node_)
      if (!used_.count(kv.first.as<std::string>())) out.push_back(kv.first.as<std::string>());
    return out;
  }

  void done() const {
    const auto left = unread();
    if (!left.empty()) unknown(left.front(), known());
  }

  [[noreturn]] void unknown(const std::string& key, const std::vector<std::string>& known) const {
    throw CaseError(fmt::format("{}: unknown key '{}' (known keys here: {})", file_, join(key),
                                known.empty() ? "none" : fmt::format("{}", fmt::join(known, ", "))));
  }

  [[noreturn]] void fail(const std::string& key, const std::string& expected,
                         const std::string& got) const {
    throw CaseError(fmt::format("{}: {}: expected {}, got {}", file_, join(key), expected, got));
  }

  // Fails on `key` beside this section, in the section that holds it: a rule between a
  // section and its neighbours (a stage action's section and its stage's engine keys).
  [[noreturn]] void fail_beside(const std::string& key, const std::string& expected, const std::string& got) const {
    const auto dot = path_.rfind('.');
    const std::string parent = dot == std::string::npos ? "" : path_.substr(0, dot);
    throw CaseError(fmt::format("{}: {}{}: expected {}, got {}", file_, parent.empty() ? "" : parent + ".", key,
                                expected, got));
  }

  [[noreturn]] void fail_here(const std::string& expected) const {
    throw CaseError(fmt::format("{}: {}: expected {}", file_, path_.empty() ? "top level" : path_,
                                expected));
  }

  const std::string& path() const { return path_; }

 private:
  // "nothing", with the likeliest typo among this section's keys when there is one.
  std::string missing(const std::string& key) const {
    std::string best;
    std::size_t best_distance = 4;
    for (const auto& kv : node_) {
      const auto other = kv.first.as<std::string>();
      const auto d = edit_distance(key, other);
      if (!used_.count(other) && d < best_distance) best = other, best_distance = d;
    }
    return best.empty() ? "nothing (the key is missing)"
                        : fmt::format("nothing (the key is missing; unknown key '{}' here looks like a typo of it)", join(best));
  }

  static std::size_t edit_distance(const std::string& a, const std::string& b) {
    std::vector<std::size_t> row(b.size() + 1);
    for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i) {
      std::size_t diagonal = row[0];
      row[0] = i;
      for (std::size_t j = 1; j <= b.size(); ++j) {
        const std::size_t up = row[j];
        row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] != b[j - 1])});
        diagonal = up;
      }
    }
    return row[b.size()];
  }

  template <class T>
  T get(const std::string& key, const char* expected) {
    used_.insert(key);
    T value;
    try {
      value = node_[key].as<T>();
    } catch (const YAML::Exception&) {
      fail(key, expected, fmt::format("'{}'", text(key)));
    }
    check_finite(key, value, expected);
    return value;
  }

  void check_finite(const std::string& key, double v, const char* expected) const {
    if (!std::isfinite(v)) fail(key, expected, fmt::format("{}", v));
  }
  void check_finite(const std::string& key, const std::vector<double>& v, const char* expected) const {
    for (double x : v) check_finite(key, x, expected);
  }
  void check_finite(const std::string& key, const std::vector<std::vector<double>>& v, const char* expected) const {
    for (const auto& x : v) check_finite(key, x, expected);
  }
  template <class T>
  void check_finite(const std::string&, const T&, const char*) const {}

  std::string text(const std::string& key) const {
    YAML::Emitter e;
    e << YAML::Flow << node_[key];
    return e.c_str();
  }

  std::string join(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

  YAML::Node node_;
  std::string path_;
  const std::string& file_;
  std::set<std::string> used_;
};

// A model chosen by name with parameters of its own (a drag law, a servo controller).
struct NamedModel {
  std::string name;
  std::map<std::string, double> parameters;
};
// Makes the model from its name and given parameters and gives every parameter it used;
// throws std::invalid_argument on one it does not have.
using ModelCheck = std::function<std::map<std::string, double>(const NamedModel&)>;
// `KEY: NAME`, or `KEY: {NAME_KEY: NAME, PARAMETER: number, ...}`; the resolved case holds
// every parameter the model used, defaults included.
NamedModel read_named_model(CaseReader& r, const std::string& key, const std::string& name_key,
                            const std::string& fallback, const std::vector<std::string>& names,
                            const ModelCheck& used_by);

}  // namespace cfddem
