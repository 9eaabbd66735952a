#include "live_line.hpp"

#include <unistd.h>

#include <cstdio>

namespace cfddem {

LiveLine::LiveLine() : enabled_(::isatty(STDERR_FILENO) == 1) {}

void LiveLine::show(const std::string& text) {
  if (!enabled_) return;
  std::lock_guard<std::mutex> lock(mutex_);
  std::fprintf(stderr, "\r%s\033[K", text.c_str());
  std::fflush(stderr);
  shown_ = true;
}

void LiveLine::disable() {
  std::lock_guard<std::mutex> lock(mutex_);
  enabled_ = false;
  shown_ = false;
}

void LiveLine::clear() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!shown_) return;
  std::fputs("\r\033[K", stderr);
  shown_ = false;
}

}  // namespace cfddem
