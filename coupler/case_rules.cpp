#include "case_rules.hpp"

namespace cfddem {

namespace {
std::map<std::string, CaseRule>& rules() {
  static std::map<std::string, CaseRule> table;
  return table;
}
}  // namespace

CaseRuleRegistration::CaseRuleRegistration(const std::string& name, CaseRule rule) {
  rules().emplace(name, std::move(rule));
}

void check_case_rules(const Case& c) {
  for (const auto& [name, rule] : rules()) rule(c);
}

}  // namespace cfddem
