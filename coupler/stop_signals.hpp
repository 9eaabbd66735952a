// SIGINT, SIGTERM or SIGHUP (a closed terminal, a lost SSH session) to the coupler: the
// run stops after the current interval, with a checkpoint; a second one stops it at once.
#pragma once

namespace cfddem::stop_signals {

void install();
// From the start of the program, before anything is written.
void ignore_broken_pipes();
int last();   // the last signal received, 0 for none
int count();  // how many were received

}  // namespace cfddem::stop_signals
