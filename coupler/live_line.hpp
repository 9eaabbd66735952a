// The run's progress as one line that rewrites itself on a terminal; log lines print
// above it (the line is cleared before each). Off when stderr is not a terminal: the
// periodic log lines are the progress then.
#pragma once

#include <spdlog/sinks/base_sink.h>

#include <atomic>
#include <cstdio>
#include <memory>
#include <mutex>
#include <string>

namespace cfddem {

class LiveLine {
 public:
  LiveLine();
  bool enabled() const { return enabled_; }
  void show(const std::string& text);  // replaces the line shown
  void clear();                        // removes it (before a log line, and at the end)
  void disable();                      // standard error is gone: shows nothing from now on

 private:
  std::atomic<bool> enabled_;
  bool shown_ = false;
  std::mutex mutex_;
};

// A console sink that clears the live line before it writes a log line, and turns itself
// (and the live line) off for good once standard error stops taking writes (a closed
// pipe or terminal): the log file goes on.
class ConsoleAboveLiveLine : public spdlog::sinks::base_sink<std::mutex> {
 public:
  ConsoleAboveLiveLine(std::shared_ptr<spdlog::sinks::sink> console, std::shared_ptr<LiveLine> live)
      : console_(std::move(console)), live_(std::move(live)) {}

 protected:
  void sink_it_(const spdlog::details::log_msg& msg) override {
    if (gone_) return;
    live_->clear();
    console_->log(msg);
    if (std::ferror(stderr)) {
      gone_ = true;
      live_->disable();
    }
  }
  void flush_() override {
    if (!gone_) console_->flush();
  }

 private:
  std::shared_ptr<spdlog::sinks::sink> console_;
  std::shared_ptr<LiveLine> live_;
  bool gone_ = false;
};

}  // namespace cfddem
