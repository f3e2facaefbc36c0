#include "cli/command.hpp"

#include <csignal>

#include "cli/run_control.hpp"

namespace gyro::cli {

std::vector<Command>& commands() {
  static std::vector<Command> registry;
  return registry;
}

bool register_command(Command command) {
  commands().push_back(std::move(command));
  return true;
}

namespace {
volatile std::sig_atomic_t g_interrupted = 0;
extern "C" void on_signal(int) { g_interrupted = 1; }
}  // namespace

void install_signal_handlers() {
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
}
bool interrupted() { return g_interrupted != 0; }

}  // namespace gyro::cli
