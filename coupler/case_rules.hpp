// Rules an application of the engine adds to what a case must satisfy before anything
// runs, beyond what the case reader checks (suffusion/ adds its test programme's order).
// Each rule registers itself from its own file and throws CaseError naming the file,
// the stage and what was expected.
#pragma once

#include <functional>
#include <map>
#include <string>

#include "cfddem/case/case.hpp"
#include "cfddem/models/registry.hpp"

namespace cfddem {

using CaseRule = std::function<void(const Case&)>;
using CaseRules = Table<CaseRule>;
CaseRules& case_rules();

// Every registered rule, in name order.
void check_case_rules(const Case& c);

}  // namespace cfddem
