#include "stop_signals.hpp"

#include <atomic>
#include <csignal>

namespace cfddem::stop_signals {

namespace {
std::atomic<int> g_last{0}, g_count{0};
void on_signal(int sig) {
  g_last = sig;
  ++g_count;
}
}  // namespace

void install() {
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
}

int last() { return g_last; }
int count() { return g_count; }

}  // namespace cfddem::stop_signals
