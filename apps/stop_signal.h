// Signals for the tools that track a sequence (not part of libmmvo). SIGINT, SIGTERM and SIGHUP (the
// terminal closed): the first sets StopFlag(), which the run checks at each frame boundary before it
// completes its outputs; a second one ends the process at once (the default action). StopSignal()
// names the signal, for the exit status 128 + signal. SIGPIPE is ignored from the start of main
// (IgnoreBrokenPipes): a log or stdout piped into `head` that goes away makes those writes fail,
// it does not kill the run, whose files are completed as usual.
#pragma once

#include <atomic>
#include <csignal>

namespace mmvo_cli {

namespace stop_signal_internal {
// Constant-initialised, so that the handler touches nothing that needs construction.
inline std::atomic<bool> requested{false};
inline volatile std::sig_atomic_t signal_number = 0;
static_assert(std::atomic<bool>::is_always_lock_free, "the stop flag is set from a signal handler");

extern "C" inline void OnStopSignal(int sig) {
  if (requested.load()) {
    std::signal(sig, SIG_DFL);
    std::raise(sig);
    return;
  }
  signal_number = sig;
  requested.store(true);
}
}  // namespace stop_signal_internal

inline void InstallStopSignalHandlers() {
  struct sigaction sa {};
  sa.sa_handler = stop_signal_internal::OnStopSignal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  sigaction(SIGHUP, &sa, nullptr);
}

inline void IgnoreBrokenPipes() { std::signal(SIGPIPE, SIG_IGN); }

inline const std::atomic<bool>& StopFlag() { return stop_signal_internal::requested; }
inline int StopSignal() { return static_cast<int>(stop_signal_internal::signal_number); }

}  // namespace mmvo_cli
