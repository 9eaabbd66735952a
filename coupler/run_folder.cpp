#include "run_folder.hpp"

#include <functional>

#include <fmt/format.h>
#include <unistd.h>

namespace fs = std::filesystem;

namespace cfddem {

namespace {
constexpr std::size_t kUnixSocketPathLimit = 100;
}

RunFolder::RunFolder(fs::path r) : root(fs::absolute(std::move(r))) {
  // Results of an earlier run in the same folder are replaced, never mixed with new ones.
  for (const auto& stale : {results(), summary(), resolved_case()}) fs::remove(stale);
  for (const auto& stale : {logs(), checkpoints()}) {
    fs::remove_all(stale);
    fs::create_directories(stale);
  }
  for (const char* process : kChildWorkdirs) {
    fs::remove_all(workdir(process));
    fs::create_directories(workdir(process));
  }
}

void RunFolder::remove_endpoints() const {
  for (const char* process : kChildWorkdirs) fs::remove(endpoint(process).substr(std::string("ipc://").size()));
}

std::string RunFolder::endpoint(const std::string& process) const {
  fs::path socket = root / fmt::format("{}.ipc", process);
  if (socket.string().size() > kUnixSocketPathLimit)
    socket = fs::temp_directory_path() / fmt::format("cfddem-{}-{}.ipc", segment_name(), process);
  return "ipc://" + socket.string();
}

std::string RunFolder::segment_name() const {
  return fmt::format("cfddem-{:x}-{}", std::hash<std::string>{}(root.string()), ::getpid());
}

}  // namespace cfddem
