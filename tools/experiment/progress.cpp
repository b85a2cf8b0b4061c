#include "experiment/progress.hpp"

#include <unistd.h>

#include <cmath>

namespace aquafel::tools {

std::string format_duration(double s) {
  const long t = std::lround(std::max(0.0, s));
  char buf[32];
  if (t >= 3600) std::snprintf(buf, sizeof buf, "%ldh%02ldm", t / 3600, (t % 3600) / 60);
  else if (t >= 60) std::snprintf(buf, sizeof buf, "%ldm%02lds", t / 60, t % 60);
  else std::snprintf(buf, sizeof buf, "%lds", t);
  return buf;
}

std::string progress_line(int done, int total, const std::string& label, double elapsed_s) {
  constexpr int kWidth = 24;
  const int fill = total > 0 ? done * kWidth / total : kWidth;
  std::string bar(static_cast<std::size_t>(fill), '#');
  bar.resize(kWidth, '.');
  char head[96];
  std::snprintf(head, sizeof head, "[%s] %d/%d %3d%%", bar.c_str(), done, total, total > 0 ? 100 * done / total : 100);
  std::string line = std::string(head) + "  " + label + "  " + format_duration(elapsed_s);
  if (done > 0 && done < total) line += ", ETA " + format_duration(elapsed_s / done * (total - done));
  return line;
}

Progress::Progress(std::FILE* out, bool enabled)
    : out_(out), drawing_(enabled && out && isatty(fileno(out))), t0_(std::chrono::steady_clock::now()) {}

void Progress::update(int done, int total, const std::string& label) {
  if (!drawing_) return;
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
  std::fprintf(out_, "\r%-110s", progress_line(done, total, label, elapsed).c_str());
  if (done == total) std::fputc('\n', out_);
  std::fflush(out_);
}

}  // namespace aquafel::tools
