#include "core/signals.h"

#include "core/exit_codes.h"

#include <csignal>

namespace airgrain {

namespace {
volatile std::sig_atomic_t received_signal = 0;
extern "C" void record_signal(int sig) {
  received_signal = sig;
}
} // namespace

void install_interrupt_handlers() {
  std::signal(SIGINT, record_signal);
  std::signal(SIGTERM, record_signal);
}
int pending_interrupt() {
  return received_signal;
}
void clear_interrupt() {
  received_signal = 0;
}
int exit_code_for_signal(int sig) {
  return sig == SIGTERM ? exit_interrupted_sigterm : exit_interrupted_sigint;
}

} // namespace airgrain
