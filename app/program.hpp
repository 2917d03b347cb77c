#pragma once
// What every splitmpc program's main does alike: read "--option VALUE" pairs from its command line,
// and stop cleanly on SIGINT, SIGTERM or SIGHUP.

#include <csignal>
#include <functional>
#include <string>

namespace splitmpc::app {

/// Calls handle(option, value) for each "--option VALUE" pair of argv[1 .. argc - 1], in order.
/// "-h" or "--help" prints `usage` to stdout and returns false (the program then exits 0); else
/// returns true. Throws splitmpc::ConfigError "OPTION: missing value" for a last option without its
/// value; `handle` throws for an option or value it refuses.
bool forEachOption(int argc, char** argv, const char* usage,
                   const std::function<void(const std::string& option, const std::string& value)>& handle);

/// Installs handlers for SIGINT, SIGTERM and SIGHUP (its terminal gone) that set the returned flag to 1 and then call `also`
/// (when not null; it must be async-signal-safe), and returns the flag: the same on every call.
volatile std::sig_atomic_t* stopOnSignals(void (*also)() = nullptr);
/// Whether one of those signals arrived since stopOnSignals (the flag it returns).
bool stopRequested();

}  // namespace splitmpc::app
