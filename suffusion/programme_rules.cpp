// The suffusion programme's order of stages (the reference paper's Fig. 3): a specimen is
// consolidated (all six walls under a servo) before it is sheared, and it is not eroded
// after shearing.
#include <fmt/format.h>

#include "actions/servo.hpp"
#include "case_rules.hpp"

namespace cfddem::suffusion {

namespace {

bool servo_on_all_walls(const StageSpec& s) {
  const ServoSpec* servo = servo_of(s);
  return servo && servo->walls.size() == kFaces.size();
}

[[noreturn]] void fail(const Case& c, const StageSpec& s, const std::string& expected, const std::string& got) {
  throw CaseError(fmt::format("{}: stage '{}': expected {}, got {}", c.source.string(), s.name, expected, got));
}

void check_programme_order(const Case& c) {
  bool consolidated = false, sheared = false;
  for (const StageSpec& s : c.stages) {
    if (s.has("loading") && !consolidated)
      fail(c, s, "an earlier stage that consolidates the specimen (a servo on all six walls) before it is sheared",
           "none");
    if (s.has("seepage") && sheared)
      fail(c, s, "seepage before shearing (a sheared specimen is not eroded in this programme)", "seepage after it");
    consolidated = consolidated || servo_on_all_walls(s);
    sheared = sheared || s.has("loading");
  }
}

const Registration<CaseRules> registration{case_rules(), "programme_rules", check_programme_order};

}  // namespace

}  // namespace cfddem::suffusion
