// SIGTERM and SIGINT ask a Zenith process to stop: the handler only sets a flag, which the main
// loop checks after every bus wait (bus waits are bounded by the next node deadline, so in real
// time that is within milliseconds; in virtual time the bus closing ends the wait). A second
// signal, when the first went unanswered, ends the process at once with 128 + signal.
#pragma once

namespace zenith::process {

/// Installs the handlers (idempotent). Throws std::system_error if sigaction fails.
void install_stop_handlers();

/// True once SIGTERM or SIGINT arrived.
bool stop_requested() noexcept;

/// The signal that asked to stop, 0 if none.
int stop_signal() noexcept;

/// For tests: as if a signal had arrived (or not).
void set_stop_requested_for_test(int signal_number) noexcept;

}  // namespace zenith::process
