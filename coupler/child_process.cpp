#include "child_process.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <deque>
#include <filesystem>
#include <fstream>
#include <thread>
#include <utility>
#include <vector>

namespace cfddem {

ChildProcess::ChildProcess(std::string name, const std::filesystem::path& executable,
                           const std::vector<std::string>& args, const std::filesystem::path& log)
    : name_(std::move(name)), log_(log) {
  std::vector<std::string> argv_strings{executable.string()};
  argv_strings.insert(argv_strings.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& s : argv_strings) argv.push_back(s.data());
  argv.push_back(nullptr);
  const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd < 0) throw std::runtime_error(fmt::format("cannot write the log {}", log.string()));
  const pid_t parent = ::getpid();
  pid_ = ::fork();
  if (pid_ < 0) throw std::runtime_error(fmt::format("cannot start {}: fork failed", name_));
  if (pid_ == 0) {
    // SIGTERM, not SIGKILL: mpirun then ends its ranks and removes its shared-memory files.
    ::prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (::getppid() != parent) ::_exit(127);
    ::dup2(fd, STDOUT_FILENO);
    ::dup2(fd, STDERR_FILENO);
    // Nothing else of the coupler's is inherited: not its sockets, and not the results
    // file, whose HDF5 lock would outlive the coupler in MPI's helper processes.
    ::close_range(3, ~0U, 0);
    ::setpgid(0, 0);  // a terminal's Ctrl-C reaches the coupler only; it stops the children
    ::signal(SIGPIPE, SIG_DFL);  // the coupler ignores it; an ignored signal would stay so after exec
    ::execv(argv[0], argv.data());
    std::fprintf(stderr, "cannot execute %s\n", argv[0]);
    ::_exit(127);
  }
  ::close(fd);
}

ChildProcess::~ChildProcess() {
  if (pid_ > 0) stop(0);
}

std::string ChildProcess::describe(int status) const {
  if (WIFEXITED(status)) return fmt::format("exited with status {}", WEXITSTATUS(status));
  if (WIFSIGNALED(status))
    return fmt::format("was killed by signal {} ({})", WTERMSIG(status), strsignal(WTERMSIG(status)));
  return "ended";
}

void ChildProcess::check_alive() {
  if (pid_ <= 0) throw ChildFailure(fmt::format("{} is not running", name_));
  int status = 0;
  if (::waitpid(pid_, &status, WNOHANG) == pid_) {
    pid_ = -1;
    throw ChildFailure(fmt::format("{} {}; last lines of {}:\n{}", name_, describe(status), log_.string(), log_tail()));
  }
}

namespace {
// Reaps `pid` if it ends within `seconds`.
bool ended_within(pid_t pid, double seconds, int& status) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < deadline) {
    if (::waitpid(pid, &status, WNOHANG) == pid) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return false;
}
}  // namespace

std::string ChildProcess::stop(double seconds) {
  if (pid_ <= 0) return "already ended";
  int status = 0;
  const pid_t pid = std::exchange(pid_, -1);
  if (ended_within(pid, seconds, status)) return describe(status);
  // First a chance to clean up (mpirun ends its ranks and removes its files on SIGTERM).
  ::kill(pid, SIGTERM);
  if (!ended_within(pid, 2.0, status)) {
    ::kill(pid, SIGKILL);
    ::waitpid(pid, &status, 0);
  }
  return "was killed after not exiting in time";
}

void adopt_orphans() { ::prctl(PR_SET_CHILD_SUBREAPER, 1); }

namespace {
std::vector<pid_t> own_children() {
  std::vector<pid_t> children;
  const pid_t self = ::getpid();
  for (const auto& entry : std::filesystem::directory_iterator("/proc")) {
    const std::string name = entry.path().filename();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream stat(entry.path() / "stat");
    std::string line;
    std::getline(stat, line);
    const auto close = line.rfind(')');  // the command name may hold spaces
    if (close == std::string::npos) continue;
    char state = 0;
    int ppid = 0;
    if (std::sscanf(line.c_str() + close + 1, " %c %d", &state, &ppid) == 2 && ppid == self)
      children.push_back(std::stoi(name));
  }
  return children;
}
}  // namespace

void end_orphans(double seconds) {
  for (pid_t p : own_children()) ::kill(p, SIGTERM);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (!own_children().empty() && std::chrono::steady_clock::now() < deadline) {
    while (::waitpid(-1, nullptr, WNOHANG) > 0) {
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  for (pid_t p : own_children()) ::kill(p, SIGKILL);
  while (::waitpid(-1, nullptr, 0) > 0) {
  }
}

std::string ChildProcess::log_tail(std::size_t lines) const {
  std::ifstream in(log_);
  std::deque<std::string> tail;
  for (std::string line; std::getline(in, line);) {
    tail.push_back(line);
    if (tail.size() > lines) tail.pop_front();
  }
  std::string out;
  for (const auto& l : tail) out += "  | " + l + "\n";
  return out.empty() ? "  | (empty)\n" : out;
}

}  // namespace cfddem
