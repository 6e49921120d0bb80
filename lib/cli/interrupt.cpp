#include "cli/interrupt.h"

#include <unistd.h>

#include <atomic>
#include <csignal>

namespace faceanim::cli {
namespace {

std::atomic<int> gSignal{0};
static_assert(std::atomic<int>::is_always_lock_free, "the signal handler needs a lock-free flag");
struct sigaction gOldInt {};
struct sigaction gOldTerm {};

constexpr char kAgain[] =
    "faceanim: interrupted again: stopping at once (temporary files are left for the next run to "
    "remove)\n";

extern "C" void onSignal(int sig) {
  int none = 0;
  if (gSignal.compare_exchange_strong(none, sig)) return;  // the first: stop between tiles
  // The second: the user will not wait for the clean-up. Only write(2) and _exit(2),
  // which are async-signal-safe; partial files exist only under temporary names.
  const ssize_t ignored = ::write(STDERR_FILENO, kAgain, sizeof kAgain - 1);
  (void)ignored;
  ::_exit(InterruptGuard::kExitCode);
}

}  // namespace

InterruptGuard::InterruptGuard() {
  gSignal.store(0);
  struct sigaction sa {};
  sa.sa_handler = onSignal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;  // no SA_RESTART: a blocking call returns so the loop sees the flag
  sigaction(SIGINT, &sa, &gOldInt);
  sigaction(SIGTERM, &sa, &gOldTerm);
}

InterruptGuard::~InterruptGuard() {
  sigaction(SIGINT, &gOldInt, nullptr);
  sigaction(SIGTERM, &gOldTerm, nullptr);
}

bool InterruptGuard::requested() { return gSignal.load() != 0; }
int InterruptGuard::signalNumber() { return gSignal.load(); }
void InterruptGuard::request(int signal) { gSignal.store(signal); }

}  // namespace faceanim::cli
