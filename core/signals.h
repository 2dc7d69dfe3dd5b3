#pragma once
// SIGINT/SIGTERM handling: the handler only records the signal; the time loop polls it, writes a
// checkpoint and exits 130/143. The recorded signal is the one process-wide flag the C signal API
// forces on us (a volatile std::sig_atomic_t); everything else stays in objects.
namespace airgrain {

void install_interrupt_handlers();
// 0 while no signal arrived, else SIGINT or SIGTERM.
int pending_interrupt();
// For tests: forget a recorded signal.
void clear_interrupt();
int exit_code_for_signal(int sig);

} // namespace airgrain
