// SPDX-License-Identifier: MIT
// SIGINT / SIGTERM as a request to stop: the handler only records the signal; the run
// loop polls interrupt_requested() between ticks and stops cleanly (summary, checkpoint).
#pragma once

namespace elbow {

// Installs the handlers for SIGINT and SIGTERM (idempotent).
void install_interrupt_handlers();
// True once a handled signal has arrived (or request_interrupt() was called).
bool interrupt_requested();
// The signal that requested the stop (SIGINT, SIGTERM), 0 if none or requested by code.
int interrupt_signal();
// Requests a stop from code (tests), and clears a request.
void request_interrupt();
void clear_interrupt();

} // namespace elbow
