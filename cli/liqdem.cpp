// liqdem: the command line, with the core as its local runner.
#include <unistd.h>

#include <csignal>
#include <iostream>

#include "cli/CliApp.hpp"
#include "server/CoreCaseRunner.hpp"
#ifdef LIQDEM_HAVE_RESULT_PLOT
#include "cli/ResultPlot.hpp"
#endif

namespace {
std::atomic<bool> interrupted{false};
}  // namespace

int main(int argc, char** argv) {
  // Ctrl-C cancels a local run cleanly (its partial result is not left looking finished).
  std::signal(SIGINT, [](int) { interrupted = true; });
  liqdem::service::CoreCaseRunner runner;
  liqdem::cli::LocalCommands local{&runner, {}};
#ifdef LIQDEM_HAVE_RESULT_PLOT
  local.plot = liqdem::plot_result;
#endif
  const liqdem::cli::CliStreams streams{std::cout, std::cerr, isatty(STDERR_FILENO) == 1,
                                        &interrupted};
  return liqdem::cli::liqdem_main(argc, argv, local, streams);
}
