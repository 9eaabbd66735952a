// The folder of one run: resolved case, logs, per-process work folders, results.
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>

namespace cfddem {

inline constexpr const char* kChildWorkdirs[] = {"dem", "cfd"};

struct RunFolder {
  // A new run replaces what an earlier run left in the folder; a resumed one keeps its
  // results, checkpoints and logs.
  enum class Keep { Nothing, Results };
  explicit RunFolder(std::filesystem::path root, Keep keep = Keep::Nothing);
  // Another run's folder, to read from: nothing in it is touched.
  static RunFolder view(const std::filesystem::path& root);
  std::filesystem::path root;
  std::filesystem::path logs() const { return root / "logs"; }
  std::filesystem::path workdir(const std::string& process) const { return root / process; }
  std::filesystem::path resolved_case() const { return root / "case.yaml"; }
  std::filesystem::path results() const { return root / "results.h5"; }
  // The XDMF index of the snapshots in results.h5, for ParaView.
  std::filesystem::path snapshot_index() const { return root / "results.xmf"; }
  std::filesystem::path summary() const { return root / "summary.json"; }
  std::filesystem::path checkpoints() const { return root / "checkpoints"; }
  // The DEM checkpoint written at the end of a stage (or of a branch's stage).
  std::filesystem::path checkpoint(const std::string& stage) const { return checkpoints() / (stage + ".restart"); }
  // The newest checkpoint inside a stage: a folder of dem.restart, fluid.state (stages
  // with a fluid) and coupler.json, replaced whole by the next one.
  std::filesystem::path stage_checkpoint() const { return checkpoints() / "in_stage"; }
  // Endpoint of a child's channel: a socket in the run folder, or under /tmp when the
  // folder's path is too long for a Unix socket.
  std::string endpoint(const std::string& process) const;
  // A child's CURVE keys with the TCP transport (owner-only), in its own folder.
  std::filesystem::path keys(const std::string& process) const { return workdir(process) / "keys.json"; }
  // Removes the socket files of the children's endpoints (ZeroMQ leaves them) and their keys.
  void remove_endpoints() const;
  // Shared-memory name unique to this folder and this coupler process.
  std::string segment_name() const;
  // Removes segments of this folder left by couplers that no longer run (killed ones).
  void remove_stale_segments() const;

 private:
  RunFolder() = default;
};

// The folder's lock (`run.lock` in it), held while a run or resume works there: a second
// one is refused at once, naming the first. The kernel drops the lock with the process
// that held it, so one left by a killed run is simply free.
class RunLock {
 public:
  // Creates the folder if needed. Throws BusyFolder when another process holds the lock.
  explicit RunLock(const std::filesystem::path& folder);
  ~RunLock();
  RunLock(const RunLock&) = delete;
  RunLock& operator=(const RunLock&) = delete;

 private:
  int fd_;
};

struct BusyFolder : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace cfddem
