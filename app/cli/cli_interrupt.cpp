#include "cli/cli_interrupt.h"

namespace ps::cli {

namespace {

volatile std::sig_atomic_t g_interrupted = 0;

extern "C" void onInterrupt(int signal) {
  g_interrupted = 1;
  std::signal(signal, SIG_DFL);
}

}  // namespace

InterruptGuard::InterruptGuard() {
  g_interrupted = 0;
  m_int = std::signal(SIGINT, onInterrupt);
  m_term = std::signal(SIGTERM, onInterrupt);
}

InterruptGuard::~InterruptGuard() {
  if (m_int != SIG_ERR) std::signal(SIGINT, m_int);
  if (m_term != SIG_ERR) std::signal(SIGTERM, m_term);
}

bool InterruptGuard::interrupted() { return g_interrupted != 0; }

}  // namespace ps::cli
