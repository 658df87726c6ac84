// What the host process has used so far: CPU time, page faults, resident memory. One place
// for the readers that report.json `host` (tb/run) and the allocator test share; none of it
// is simulated state, so none of it may reach a result that must be reproducible.
#pragma once

#include <cstdint>

namespace dm642 {

// CPU time of the whole process (every thread: OpenCV may use its pool) in seconds.
double process_cpu_s();

// Minor page faults of the process so far (first touches of fresh memory). Counted because
// on the paravirtualised VMs we measure on one costs ~15 us of CPU (docs/performance.md), so a
// short run's first touches weigh as much as its platform modelling.
uint64_t process_minor_faults();

// Peak resident memory of the process so far in MiB (getrusage's high-water mark).
double process_peak_rss_mb();

// Resident memory now in MiB (/proc/self/statm); 0 where that file cannot be read.
double process_resident_mb();

}  // namespace dm642
