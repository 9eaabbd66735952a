// The stages in the order they run: the shared ones, then those run once per branch once
// per value of the case's planned list, each branch starting from the last shared stage's checkpoint; and
// where a resumed run takes the plan up again.
#pragma once

#include <cstddef>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "cfddem/case/case.hpp"

namespace cfddem {

struct PlannedStage {
  int index;                       // into the case's stages
  std::string label;               // its name in the results
  std::optional<double> branch_value;  // the branch's value of the planned list [Pa]
  bool starts_branch = false;
};

std::vector<PlannedStage> plan(const Case& c);

// The stage's spec as it runs in its branch: the branch's value as its branch_value (the
// servo's target where it says so), and a stiffness number makes the branch's own
// modulus and step.
StageSpec planned_spec(const Case& c, const PlannedStage& planned);

// The first planned stage to run: the one after the last that both completed (its
// summary is in `done`) and left its stage-end checkpoint.
std::size_t first_to_run(const std::vector<PlannedStage>& stages, const nlohmann::json& done,
                         const std::function<bool(const std::string& label)>& has_checkpoint);

// The stage-end checkpoint (by stage label) that planned stage `i` starts from when no
// checkpoint inside it is taken up: a branch's first stage starts from the last shared
// stage's, the first stage of a resumed run from the one before it; none otherwise (the
// DEM goes on from where it is).
std::optional<std::string> starts_from(const Case& c, const std::vector<PlannedStage>& stages, std::size_t i,
                                       std::size_t first);

// The label of a stage in one branch, e.g. shear_100kPa (the planned values are stresses).
std::string branch_label(const std::string& stage, double branch_value);

}  // namespace cfddem
