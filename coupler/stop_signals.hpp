// SIGINT or SIGTERM to the coupler: the run stops after the current interval, with a
// checkpoint; a second one stops it at once.
#pragma once

namespace cfddem::stop_signals {

void install();
int last();   // the last signal received, 0 for none
int count();  // how many were received

}  // namespace cfddem::stop_signals
