// The gyro command-line tool: one subcommand per model (apps/commands/*.cpp).

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "cli/command.hpp"
#include "cli/config.hpp"
#include "cli/output.hpp"
#include "cli/prepare_run.hpp"
#include "cli/run_control.hpp"
#include "cli/summary.hpp"
#include "gyro/errors.hpp"
#include "gyro/version.hpp"

namespace {

/// A closed standard stream (`2>&-`) would hand its descriptor to the next file opened (the CSV, whose
/// rows would then mix with the messages): keep 0, 1 and 2 open, on /dev/null if need be.
void keep_standard_descriptors_open() {
  for (int fd = 0; fd <= 2; ++fd) {
    if (::fcntl(fd, F_GETFD) != -1 || errno != EBADF) continue;
    const int n = ::open("/dev/null", fd == 0 ? O_RDONLY : O_WRONLY);
    if (n >= 0 && n != fd) {
      ::dup2(n, fd);
      ::close(n);
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  using namespace gyro::cli;
  keep_standard_descriptors_open();
  CLI::App app{"gyro: simulation and analysis of classical gyroscopic instruments"};
  app.set_version_flag("--version", std::string("gyro ") + gyro::kVersion);
  app.require_subcommand(1, 1);
  const std::vector<std::pair<CLI::App*, RunFn>> runs = add_subcommands(app);
  try {
    // CLI11 parses a reversed argument vector; --config is expanded first, by toml++, strictly (cli/config.cpp)
    std::vector<std::string> args(argv + 1, argv + argc);
    if (!args.empty()) {
      for (auto& [sub, run] : runs) {
        if (args.front() != sub->get_name()) continue;
        std::vector<std::string> tail = expand_config({args.begin() + 1, args.end()}, *sub);
        args.resize(1);
        args.insert(args.end(), tail.begin(), tail.end());
      }
    }
    std::reverse(args.begin(), args.end());
    app.parse(args);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "gyro: error: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const gyro::InvalidParameter& e) {
    std::cerr << "gyro: error: " << e.what() << "\n";
    return kExitBadInput;
  }
  install_signal_handlers();
  for (auto& [sub, run] : runs) {
    if (!sub->parsed()) continue;
    const std::string who = "gyro " + sub->get_name();
    try {
      prepare_run(*sub);
      const int status = run();
      // an output whose last write or close failed in a destructor (cli/output.hpp)
      if (!pending_io_error().empty()) {
        std::cerr << who << ": I/O error: " << pending_io_error() << "\n";
        return kExitIoError;
      }
      return status;
    } catch (const IoError& e) {
      std::cerr << who << ": I/O error: " << e.what() << "\n";
      return kExitIoError;
    } catch (const Interrupted&) {
      std::cerr << who << ": interrupted\n";
      return kExitInterrupted;
    } catch (const gyro::InvalidParameter& e) {
      std::cerr << who << ": error: " << e.what() << "\n";
      return kExitBadInput;
    } catch (const gyro::SolverError& e) {
      std::cerr << who << ": solver failure: " << e.what() << "\n";
      return kExitSolverFailure;
    } catch (const std::exception& e) {
      std::cerr << who << ": error: " << e.what() << "\n";
      return 1;
    }
  }
  return kExitBadInput;
}
