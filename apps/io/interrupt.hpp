#pragma once
// Ctrl-C and SIGTERM: the first stops the search (the app then writes the
// best result so far, marked "interrupted"), the second aborts at once. The
// library sees only a flag (BranchAndBoundSettings::stop), so that other
// front ends (Python) can stop a search their own way.
#include <atomic>

namespace io {

/// Takes over SIGINT and SIGTERM for the whole process; call it first in
/// main, before any thread starts: the signals are blocked in every thread
/// and received by a thread of their own, which may then use the ordinary
/// library (removing staging directories is not async-signal-safe). The
/// first signal sets the returned flag and says so on stderr; the second
/// (or the first, after abort_on_interrupt()) removes every uncommitted
/// output (io::discard_uncommitted_outputs) and exits with 128 + signal.
/// Child processes inherit the blocked signals: apps that start any must
/// not call this.
const std::atomic<bool>& handle_interrupts();

/// From now on an interrupt aborts at once: for stages that cannot stop
/// early and have no partial result worth writing.
void abort_on_interrupt();

/// The signal that set the flag, 0 if none; an interrupted run that wrote
/// its result exits with 128 + this (130 for Ctrl-C, as shells expect).
int interrupt_signal();

}  // namespace io
