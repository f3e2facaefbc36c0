#include "cli/command.hpp"

#include <signal.h>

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

RunFn setup_subcommand(const Command& command, CLI::App& app) {
  // a repeated option takes its last value, so the command line overrides --config
  app.option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  app.add_option("--config",
                 "read options from a TOML file whose keys are the option names without -- "
                 "(flags: true/false); the command line wins");
  return command.setup(app);
}

std::vector<std::pair<CLI::App*, RunFn>> add_subcommands(CLI::App& app) {
  std::vector<std::pair<CLI::App*, RunFn>> runs;
  for (auto& c : commands()) {
    CLI::App* sub = app.add_subcommand(c.name, c.description);
    runs.emplace_back(sub, setup_subcommand(c, *sub));
  }
  return runs;
}

namespace {
extern "C" void on_signal(int) { detail::signal_flag = 1; }
}  // namespace

void install_signal_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;  // a write in progress completes; the run stops at its next poll
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) ::sigaction(sig, &sa, nullptr);
  // a file-size limit (ulimit -f) fails the write with EFBIG, reported with the file's name (exit 4)
  std::signal(SIGXFSZ, SIG_IGN);
}

}  // namespace gyro::cli
