// A child process of the run (dem_proc, cfd_<solver>), its log, and its end.
#pragma once

#include <sys/types.h>

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace cfddem {

// A child that died: the message names it, gives its exit status and its log's tail.
struct ChildFailure : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class ChildProcess {
 public:
  // Starts `executable` with `args`; stdout and stderr go to `log`. The child is killed
  // by the kernel if the coupler dies (PR_SET_PDEATHSIG).
  ChildProcess(std::string name, const std::filesystem::path& executable, const std::vector<std::string>& args,
               const std::filesystem::path& log);
  ~ChildProcess();  // terminates the child if it still runs
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  // Throws ChildFailure if the child has ended (for any reason).
  void check_alive();
  // Waits up to `seconds` for a clean exit, then kills it. Returns the exit description.
  std::string stop(double seconds);
  const std::string& name() const { return name_; }
  std::string log_tail(std::size_t lines = 20) const;

 private:
  std::string describe(int status) const;
  std::string name_;
  std::filesystem::path log_;
  pid_t pid_ = -1;
};

// The coupler adopts its children's orphans (MPI's orted outlives a killed dem_proc);
// ending them is then its job: adopt_orphans() at start, end_orphans() at the end.
void adopt_orphans();
void end_orphans(double seconds);

}  // namespace cfddem
