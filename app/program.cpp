#include "app/program.hpp"

#include <iostream>

#include "model/config_error.hpp"

namespace splitmpc::app {

namespace {
volatile std::sig_atomic_t g_stop = 0;
void (*volatile g_also)() = nullptr;
void onStopSignal(int) {
  g_stop = 1;
  if (g_also) g_also();
}
}  // namespace

bool forEachOption(int argc, char** argv, const char* usage,
                   const std::function<void(const std::string& option, const std::string& value)>& handle) {
  for (int i = 1; i < argc; ++i) {
    const std::string option = argv[i];
    if (option == "-h" || option == "--help") {
      std::cout << usage;
      return false;
    }
    if (i + 1 >= argc) throw ConfigError(option + ": missing value");
    handle(option, argv[++i]);
  }
  return true;
}

volatile std::sig_atomic_t* stopOnSignals(void (*also)()) {
  g_also = also;
  struct sigaction sa {};
  sa.sa_handler = onStopSignal;
  sigemptyset(&sa.sa_mask);
  ::sigaction(SIGINT, &sa, nullptr);
  ::sigaction(SIGTERM, &sa, nullptr);
  ::sigaction(SIGHUP, &sa, nullptr);
  return &g_stop;
}

bool stopRequested() { return g_stop != 0; }

}  // namespace splitmpc::app
