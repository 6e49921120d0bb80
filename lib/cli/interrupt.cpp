#include "cli/interrupt.h"

#include <atomic>
#include <csignal>

namespace faceanim::cli {
namespace {

std::atomic<int> gSignal{0};
struct sigaction gOldInt {};
struct sigaction gOldTerm {};

extern "C" void onSignal(int sig) { gSignal.store(sig); }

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
