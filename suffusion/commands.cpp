// The suffusion programme's own subcommand, `cfddem analyse` (analyse.py, installed beside
// cfddem as cfddem_analyse.py).
#include "commands.hpp"

namespace cfddem::suffusion {

namespace {
const Registration<ScriptCommands> analyse{
    script_commands(), "analyse", "the paper's figures and table3.md from a run folder or a folder of runs"};
}  // namespace

}  // namespace cfddem::suffusion
