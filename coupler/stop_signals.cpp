#include "stop_signals.hpp"

#include <atomic>
#include <csignal>
#include <initializer_list>

namespace cfddem::stop_signals {

namespace {
std::atomic<int> g_last{0}, g_count{0};
void on_signal(int sig) {
  g_last = sig;
  ++g_count;
}
}  // namespace

void install() {
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) std::signal(sig, on_signal);
}

void ignore_broken_pipes() {
  // A log reader that went away (`cfddem run ... 2>&1 | head`) must not end the run: the
  // write fails instead, and the console sink turns itself off (live_line.hpp).
  std::signal(SIGPIPE, SIG_IGN);
}

int last() { return g_last; }
int count() { return g_count; }

}  // namespace cfddem::stop_signals
