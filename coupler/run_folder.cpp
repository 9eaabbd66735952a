#include "run_folder.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <signal.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>

namespace fs = std::filesystem;

namespace cfddem {

namespace {
constexpr std::size_t kUnixSocketPathLimit = 100;
}

RunFolder::RunFolder(fs::path r, Keep keep) : root(fs::absolute(std::move(r))) {
  if (keep == Keep::Nothing) {
    // Results of an earlier run in the same folder are replaced, never mixed with new ones.
    for (const auto& stale : {results(), summary(), resolved_case()}) fs::remove(stale);
    for (const auto& stale : {logs(), checkpoints()}) fs::remove_all(stale);
  }
  for (const auto& dir : {logs(), checkpoints()}) fs::create_directories(dir);
  for (const char* process : kChildWorkdirs) {
    fs::remove_all(workdir(process));
    fs::create_directories(workdir(process));
  }
  remove_endpoints();
  remove_stale_segments();
}

RunFolder RunFolder::view(const fs::path& root) {
  RunFolder folder;
  folder.root = fs::absolute(root);
  return folder;
}

void RunFolder::remove_endpoints() const {
  for (const char* process : kChildWorkdirs) {
    fs::remove(endpoint(process).substr(std::string("ipc://").size()));
    fs::remove(keys(process));
  }
}

std::string RunFolder::endpoint(const std::string& process) const {
  fs::path socket = root / fmt::format("{}.ipc", process);
  if (socket.string().size() > kUnixSocketPathLimit)
    socket = fs::temp_directory_path() / fmt::format("cfddem-{}-{}.ipc", segment_name(), process);
  return "ipc://" + socket.string();
}

namespace {

std::string segment_prefix(const fs::path& root) {
  return fmt::format("cfddem-{:x}-", std::hash<std::string>{}(root.string()));
}

// A killed process stays a zombie until its parent reaps it: that is not running.
bool running(pid_t pid) {
  if (::kill(pid, 0) != 0 && errno == ESRCH) return false;
  std::ifstream stat(fmt::format("/proc/{}/stat", pid));
  std::string skip, state;
  stat >> skip >> skip >> state;  // pid, (name), state; names here have no spaces
  return state != "Z";
}

}  // namespace

std::string RunFolder::segment_name() const { return segment_prefix(root) + std::to_string(::getpid()); }

void RunFolder::remove_stale_segments() const {
  const std::string prefix = segment_prefix(root);
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator("/dev/shm", ec)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind(prefix, 0) != 0) continue;
    const pid_t owner = static_cast<pid_t>(std::strtol(name.c_str() + prefix.size(), nullptr, 10));
    if (owner > 0 && !running(owner)) fs::remove(entry.path(), ec);
  }
}

RunLock::RunLock(const fs::path& folder) {
  fs::create_directories(folder);
  const fs::path path = folder / "run.lock";
  // Close-on-exec: a child that outlived its coupler must not keep the folder locked.
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw std::runtime_error(fmt::format("cannot open {}: {}", path.string(), std::strerror(errno)));
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    std::string holder;
    std::getline(std::ifstream(path), holder);
    ::close(fd_);
    throw BusyFolder(fmt::format("{}: another cfddem ({}) is running in this folder; wait for it, or stop it "
                                 "(`kill -TERM PID` checkpoints it)",
                                 folder.string(), holder.empty() ? "pid unknown" : holder));
  }
  const std::string me = fmt::format("pid {}", ::getpid());
  if (::ftruncate(fd_, 0) != 0 || ::pwrite(fd_, me.data(), me.size(), 0) != static_cast<ssize_t>(me.size())) {
    const int error = errno;
    ::close(fd_);
    throw std::runtime_error(fmt::format("cannot write {}: {}", path.string(), std::strerror(error)));
  }
}

RunLock::~RunLock() { ::close(fd_); }

}  // namespace cfddem
