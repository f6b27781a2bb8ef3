#include "cli/local/LocalCommands.hpp"

#include <chrono>
#include <cstdio>
#include <optional>

#include "cli/common/ProgressDisplay.hpp"
#include "core/figures/FigurePlotter.hpp"
#include "core/run/RunProgressFile.hpp"
#include "core/verification/VerificationReport.hpp"

namespace liqdem::cli {

namespace {

nlohmann::json case_errors_json(const std::vector<CaseError>& errors) {
  auto list = nlohmann::json::array();
  for (const auto& error : errors) list.push_back({{"path", error.path}, {"message", error.message}});
  return list;
}

}  // namespace

int LocalCommands::validate() {
  const auto case_json = read_case(options_.case_file);
  const auto errors = runner_.validate(case_json);
  if (options_.json) {
    streams_.out << nlohmann::json{{"valid", errors.empty()}, {"errors", case_errors_json(errors)}}.dump()
                 << '\n';
  } else if (errors.empty()) {
    streams_.out << options_.case_file.string() << " is valid\n";
  } else {
    print_case_errors(streams_.err, options_.case_file.string(), case_errors_json(errors));
  }
  return errors.empty() ? kExitOk : kExitUsage;
}

int LocalCommands::run() {
  const auto case_json = read_case(options_.case_file);
  if (const auto errors = runner_.validate(case_json); !errors.empty()) {
    print_case_errors(streams_.err, options_.case_file.string(), case_errors_json(errors));
    return kExitUsage;
  }
  RunOptions run_options;
  // A relative start_from.result is taken from the case file's folder, not the working one.
  if (const auto start = case_json.find("start_from");
      start != case_json.end() && start->is_object() && start->contains("result") &&
      start->at("result").is_string()) {
    const std::filesystem::path file = start->at("result").get<std::string>();
    run_options.start_from = file.is_absolute() ? file : options_.case_file.parent_path() / file;
  }
  run_options.result_file = options_.output.empty()
                                ? std::filesystem::path(options_.case_file.stem().string() + ".h5")
                                : options_.output;
  run_options.threads = options_.threads;
  run_options.cancel = streams_.interrupted;
  ProgressDisplay display(streams_.err, streams_.err_is_terminal && !options_.json,
                          options_.case_file.filename().string());
  // The progress file is rewritten at most once a second: another process polls it (liqdemd's
  // Slurm executor, every few seconds), and on a shared file system every rewrite costs.
  auto progress_file = options_.progress_file;
  std::optional<std::chrono::steady_clock::time_point> progress_written;
  run_options.on_progress = [&](const RunProgress& progress) {
    display.update({"running", progress.fraction, progress.simulated_time, progress.stage,
                    progress.eta_seconds});
    const auto now = std::chrono::steady_clock::now();
    if (progress_file.empty() || (progress_written && now - *progress_written < std::chrono::seconds(1))) return;
    progress_written = now;
    try {
      write_progress_file(progress_file, progress);
    } catch (const std::runtime_error& error) {
      // Progress is for watching; a run of hours is not failed for it.
      streams_.err << error.what() << "; the run goes on without it\n";
      progress_file.clear();
    }
  };
  RunSummary summary;
  try {
    summary = runner_.run(case_json, run_options);
  } catch (const RunCancelled&) {
    display.finish();
    streams_.err << "run cancelled\n";
    return kExitJobFailed;
  } catch (const std::invalid_argument&) {
    display.finish();
    throw;
  } catch (const std::exception& error) {
    display.finish();
    streams_.err << "run failed: " << error.what() << '\n';
    return kExitJobFailed;
  }
  display.finish();
  if (options_.json) {
    streams_.out << nlohmann::json{{"result_file", run_options.result_file.string()},
                                   {"wall_seconds", summary.wall_seconds},
                                   {"steps", summary.steps},
                                   {"particle_steps_per_second", summary.particle_steps_per_second},
                                   {"liquefied", summary.liquefied}}
                        .dump()
                 << '\n';
  } else {
    char text[160];
    std::snprintf(text, sizeof text, ": %lld steps in %.1f s (%.3g particle-steps/s)%s\n",
                  summary.steps, summary.wall_seconds, summary.particle_steps_per_second,
                  summary.liquefied ? ", liquefied" : "");
    streams_.out << "wrote " << run_options.result_file.string() << text;
  }
  return kExitOk;
}

int LocalCommands::plot() {
  const auto output = options_.output.empty()
                          ? std::filesystem::path(options_.result_file.stem().string() + "-plots")
                          : options_.output;
  const auto files =
      plot_result(options_.result_file, output, parse_figure_format(options_.figure_format));
  if (options_.json) {
    auto list = nlohmann::json::array();
    for (const auto& file : files) list.push_back(file.string());
    streams_.out << nlohmann::json{{"files", list}}.dump() << '\n';
  } else {
    for (const auto& file : files) streams_.out << "wrote " << file.string() << '\n';
  }
  return kExitOk;
}

int LocalCommands::verify() {
  verification::VerifyOptions v;
  v.quick = options_.quick;
  v.stability = !options_.no_stability;
  v.only = options_.cases;
  v.report = options_.report;
  v.format = parse_figure_format(options_.report_format);
  const verification::VerifySummary summary = verification::run_verify(v, streams_.out);
  return summary.passed() ? kExitOk : kExitJobFailed;
}

}  // namespace liqdem::cli

