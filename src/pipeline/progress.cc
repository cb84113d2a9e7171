#include "mmvo/pipeline/progress.h"

#include <unistd.h>

namespace mmvo {

ProgressReporter::ProgressReporter(std::string label, int total, std::FILE* out, bool enabled)
    : label_(std::move(label)), total_(total), out_(out), enabled_(enabled), tty_(isatty(fileno(out)) != 0) {}

void ProgressReporter::Update(int done, const std::string& extra) {
  done_ = done;
  if (!enabled_) return;
  const double ms = clock_.ElapsedMs();
  const int decile = total_ > 0 ? done * 10 / total_ : 0;
  if (tty_ ? ms - last_print_ms_ < 200.0 : decile == last_decile_) return;
  last_print_ms_ = ms;
  last_decile_ = decile;
  const double fps = ms > 0 ? done / (ms / 1000.0) : 0.0;
  const double eta = fps > 0 && total_ > done ? (total_ - done) / fps : 0.0;
  std::fprintf(out_, "%s[%s] %d/%d frames  %.1f fps  ETA %.1f s  %s%s", tty_ ? "\r\033[K" : "", label_.c_str(), done,
               total_, fps, eta, extra.c_str(), tty_ ? "" : "\n");
  std::fflush(out_);
}

void ProgressReporter::Finish() {
  if (!enabled_) return;
  const double s = clock_.ElapsedMs() / 1000.0;
  std::fprintf(out_, "%s[%s] %d/%d frames in %.1f s (%.1f fps)\n", tty_ ? "\r\033[K" : "", label_.c_str(), done_,
               total_, s, s > 0 ? done_ / s : 0.0);
  std::fflush(out_);
}

}  // namespace mmvo
