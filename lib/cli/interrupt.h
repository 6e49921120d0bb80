#pragma once

namespace faceanim::cli {

/// Turns SIGINT and SIGTERM into a flag while it lives, so a long run can stop between
/// the renderer's tiles, clean up its temporary files and exit with code 130. A second
/// signal while the flag is set ends the process at once with code 130 (kExitCode): only
/// temporary names may then hold partial files, which a later run removes. The previous
/// handlers come back when it is destroyed. One at a time per process.
class InterruptGuard {
 public:
  /// The exit code of an interrupted run, also the one a second signal exits with.
  static constexpr int kExitCode = 130;

  InterruptGuard();
  ~InterruptGuard();
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;

  /// True once SIGINT or SIGTERM arrived.
  static bool requested();
  /// The signal that arrived (SIGINT or SIGTERM), or 0.
  static int signalNumber();
  /// Sets the flag as a signal would (for tests); unlike a signal, never exits.
  static void request(int signal);
};

}  // namespace faceanim::cli
