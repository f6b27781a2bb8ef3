#include "cli/CliApp.hpp"

#include <CLI/CLI.hpp>

#include "cli/SweepCommands.hpp"
#include "cli/local/LocalCommands.hpp"
#include "cli/remote/ServiceClient.hpp"
#include "cli/remote/ServiceCommands.hpp"

namespace liqdem::cli {

int liqdem_main(int argc, const char* const* argv, service::CaseRunner& runner,
                const CliStreams& streams) {
  CliOptions options;
  CLI::App app("liqdem: grain-scale liquefaction simulator; runs cases locally or on liqdemd");
  app.require_subcommand(1);
  app.add_option("--server", options.server, "liqdemd address")
      ->envname("LIQDEM_SERVER")
      ->capture_default_str();
  app.add_option("--token", options.token, "bearer token of liqdemd")->envname("LIQDEM_TOKEN");
  app.add_flag("--json", options.json, "machine-readable output on stdout");
  app.add_option("--retry-for", options.retry_for,
                 "seconds submit and wait keep trying while liqdemd does not answer")
      ->check(CLI::Range(0.0, 86400.0))
      ->capture_default_str();

  const auto id_option = [&](CLI::App* command) {
    command->add_option("ID", options.id, "job id")->required()->check(CLI::PositiveNumber);
  };
  auto* submit = app.add_subcommand("submit", "submit a case to liqdemd");
  submit->add_option("CASE", options.case_file, "case JSON file")->required()->check(CLI::ExistingFile);
  submit->add_flag("--wait", options.wait, "wait for the job to finish, showing progress");
  submit->add_option("--interval", options.interval, "seconds between status polls")
      ->check(CLI::Range(0.05, 60.0))
      ->capture_default_str();
  auto* list = app.add_subcommand("list", "list jobs, newest first");
  list->add_option("--state", options.state, "only jobs in this state")
      ->check(CLI::IsMember({"queued", "running", "succeeded", "failed", "cancelled"}));
  list->add_option("--limit", options.limit, "jobs per page")->check(CLI::Range(1, 1000))->capture_default_str();
  list->add_option("--offset", options.offset, "jobs to skip")->check(CLI::NonNegativeNumber);
  auto* status = app.add_subcommand("status", "state and progress of a job");
  id_option(status);
  auto* wait = app.add_subcommand("wait", "wait for a job to finish; exit 1 if it did not succeed");
  id_option(wait);
  wait->add_option("--interval", options.interval, "seconds between status polls")
      ->check(CLI::Range(0.05, 60.0))
      ->capture_default_str();
  auto* fetch = app.add_subcommand("fetch", "download the HDF5 result of a job");
  id_option(fetch);
  fetch->add_option("-o,--output", options.output, "file to write (default job-ID.h5)");
  auto* cancel = app.add_subcommand("cancel", "cancel a queued or running job");
  id_option(cancel);
  auto* run = app.add_subcommand("run", "run a case here, without liqdemd");
  run->add_option("CASE", options.case_file, "case JSON file")->required()->check(CLI::ExistingFile);
  run->add_option("-o,--output", options.output, "result file (default CASE-stem.h5)");
  run->add_option("--threads", options.threads, "threads (0: all)")->check(CLI::NonNegativeNumber);
  run->add_option("--progress-file", options.progress_file,
                  "keep the run's latest progress in this JSON file (rewritten about once a second)");
  auto* validate = app.add_subcommand("validate", "check a case; list every error with its path");
  validate->add_option("CASE", options.case_file, "case JSON file")->required()->check(CLI::ExistingFile);
  auto* plot = app.add_subcommand("plot", "draw the paper's figures from a result file (gnuplot)");
  plot->add_option("RESULT", options.result_file, "HDF5 result file")->required()->check(CLI::ExistingFile);
  plot->add_option("-o,--output", options.output, "folder for the plots (default RESULT-stem-plots)");
  plot->add_option("--format", options.figure_format, "picture format")
      ->check(CLI::IsMember({"png", "svg"}))
      ->capture_default_str();

  auto* verify = app.add_subcommand(
      "verify", "run the analytical cases over resolution sweeps and the stability matrix; write the report");
  verify->add_flag("--quick", options.quick, "short sweeps and the small stability matrix (about a minute)");
  verify->add_flag("--no-stability", options.no_stability, "skip the stability matrix");
  verify->add_option("--case", options.cases, "run only these cases (repeatable)");
  verify->add_option("-o,--output", options.report, "report file; plots go into a folder named after it")
      ->capture_default_str();
  verify->add_option("--format", options.report_format, "plot format")
      ->check(CLI::IsMember({"png", "svg"}))
      ->capture_default_str();

  SweepCommandLine sweep(app);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& error) {
    return app.exit(error, streams.out, streams.err) == 0 ? kExitOk : kExitUsage;
  }

  LocalCommands local(options, runner, streams);
  ServiceCommands remote(options, streams);
  try {
    if (submit->parsed()) return remote.submit();
    if (list->parsed()) return remote.list();
    if (status->parsed()) return remote.status();
    if (wait->parsed()) return remote.wait();
    if (fetch->parsed()) return remote.fetch();
    if (cancel->parsed()) return remote.cancel();
    if (run->parsed()) return local.run();
    if (validate->parsed()) return local.validate();
    if (verify->parsed()) return local.verify();
    if (sweep.parsed()) return sweep.run(options, runner, streams);
    return local.plot();
  } catch (const ServiceRefused& refused) {
    if (refused.body.contains("errors")) {
      print_case_errors(streams.err, sweep.parsed() ? std::string("the sweep") : options.case_file.string(),
                        refused.body.at("errors"));
    } else {
      streams.err << "liqdem: " << refused.what() << '\n';
    }
    return refused.status >= 500 ? kExitUnreachable : kExitUsage;
  } catch (const ServiceUnreachable& error) {
    streams.err << "liqdem: " << error.what() << '\n';
    return kExitUnreachable;
  } catch (const UsageError& error) {
    streams.err << "liqdem: " << error.what() << '\n';
    return kExitUsage;
  } catch (const std::invalid_argument& error) {
    streams.err << "liqdem: " << error.what() << '\n';
    return kExitUsage;
  } catch (const std::exception& error) {
    streams.err << "liqdem: " << error.what() << '\n';
    return kExitJobFailed;
  }
}

}  // namespace liqdem::cli
