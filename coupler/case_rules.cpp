#include "case_rules.hpp"

namespace cfddem {

CaseRules& case_rules() {
  static CaseRules rules{"case rule"};
  return rules;
}

void check_case_rules(const Case& c) {
  for (const auto& [name, rule] : case_rules().entries()) rule(c);
}

}  // namespace cfddem
