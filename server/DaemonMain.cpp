#include "server/DaemonMain.hpp"

#include <csignal>
#include <iostream>

#include "server/Daemon.hpp"

namespace liqdem::service {

int liqdemd_main(int argc, const char* const* argv, const CaseRunnerFactory& make_runner) {
  CLI::App app("liqdemd: the liqdem job daemon (HTTP API under /v1, SQLite job queue)");
  DaemonCommandLine command_line(app);
  DaemonConfig config;
  try {
    app.parse(argc, argv);
    config = command_line.finish();
  } catch (const CLI::ParseError& error) {
    return app.exit(error) == 0 ? 0 : 2;
  } catch (const std::invalid_argument& error) {
    std::cerr << "liqdemd: " << error.what() << '\n';
    return 2;
  }

  // Block the stop signals before any thread starts, so every thread inherits the mask and
  // only sigwait below receives them.
  sigset_t stop_signals;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGTERM);
  sigaddset(&stop_signals, SIGINT);
  pthread_sigmask(SIG_BLOCK, &stop_signals, nullptr);
  std::signal(SIGPIPE, SIG_IGN);

  try {
    const auto runner = make_runner(config);
    Daemon daemon(config, *runner);
    std::cout << "liqdemd listening on http://" << config.listen << ":" << daemon.port()
              << std::endl;
    int received = 0;
    sigwait(&stop_signals, &received);
    std::cerr << "liqdemd: " << (received == SIGTERM ? "SIGTERM" : "SIGINT")
              << (config.executor == "slurm"
                      ? ", stopping: batch jobs stay in Slurm, the next liqdemd re-attaches to them\n"
                      : ", stopping: running jobs go back to the queue\n");
    daemon.stop();
  } catch (const std::exception& error) {
    std::cerr << "liqdemd: " << error.what() << '\n';
    return 1;
  }
  return 0;
}

}  // namespace liqdem::service
