#pragma once

namespace faceanim::cli {

/// Turns SIGINT and SIGTERM into a flag while it lives, so a long run can stop after the
/// frames in flight, clean up its temporary files and exit with code 130. The previous
/// handlers come back when it is destroyed. One at a time per process.
class InterruptGuard {
 public:
  InterruptGuard();
  ~InterruptGuard();
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;

  /// True once SIGINT or SIGTERM arrived.
  static bool requested();
  /// The signal that arrived (SIGINT or SIGTERM), or 0.
  static int signalNumber();
  /// Sets the flag as a signal would (for tests).
  static void request(int signal);
};

}  // namespace faceanim::cli
