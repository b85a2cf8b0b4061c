#pragma once
/// Progress of a long experiment on a terminal: a bar, the runs done, the elapsed time and an
/// ETA. Silent when the stream is not a terminal (CI, pipes, files) or with --quiet.
#include <chrono>
#include <cstdio>
#include <string>

namespace aquafel::tools {

/// "1h02m", "3m07s", "42s".
std::string format_duration(double seconds);

/// One progress line: "[#####.....] 12/40  30%  aquafel_federated seed 1000003  1m02s, ETA 2m25s".
/// The ETA is the mean time per finished run times the runs left (none before the first).
std::string progress_line(int done, int total, const std::string& label, double elapsed_s);

class Progress {
 public:
  /// `enabled`: draw at all (false with --quiet); drawing also needs `out` to be a terminal.
  Progress(std::FILE* out, bool enabled);
  /// Called after each run (from any thread, under the caller's lock).
  void update(int done, int total, const std::string& label);
  bool drawing() const { return drawing_; }

 private:
  std::FILE* out_;
  bool drawing_;
  std::chrono::steady_clock::time_point t0_;
};

}  // namespace aquafel::tools
