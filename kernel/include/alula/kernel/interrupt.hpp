// SIGINT and SIGTERM during `alula run`: the handler only records the signal; the
// analyses look at it after every accepted step (time step, load step, path step),
// stop there with every output written, and the run ends with status "interrupted".
// A second signal of either kind ends the process at once (the default action), for a
// step that takes too long to finish.
#pragma once

namespace alula::kernel {

// Installs the handlers (once per process; `alula run` calls it).
void install_interrupt_handlers();
// The signal that asked the run to stop (SIGINT, SIGTERM), 0 if none.
int interrupt_signal();
// "SIGINT", "SIGTERM" or "signal N".
const char* signal_name(int sig);

}  // namespace alula::kernel
