// The liqdem command line driven in-process against a real in-process daemon over loopback;
// the local commands run with the scripted runner in place of the core.
#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <thread>

#include <gtest/gtest.h>

#include "cli/CliApp.hpp"
#include "cli/common/ProgressDisplay.hpp"
#include "core/run/RunProgressFile.hpp"
#include "server/Daemon.hpp"
#include "tests/service/ScriptedCaseRunner.hpp"
#include "tests/service/ServiceTestSupport.hpp"

namespace liqdem::cli {
namespace {

using namespace service::testing;

struct CliRun {
  int exit_code;
  std::string out;
  std::string err;
};

class Cli : public ::testing::Test {
 protected:
  void start_daemon(service::DaemonConfig config) {
    daemon_ = std::make_unique<service::Daemon>(config, runner_);
    server_ = "http://127.0.0.1:" + std::to_string(daemon_->port());
  }
  void start_daemon() { start_daemon(loopback_config(folder_.path() / "data", 2)); }

  CliRun liqdem(std::vector<std::string> args, bool terminal = false) {
    args.insert(args.begin(), "liqdem");
    std::vector<const char*> argv;
    for (const auto& arg : args) argv.push_back(arg.c_str());
    std::ostringstream out, err;
    const CliStreams streams{out, err, terminal, &interrupted_};
    const int code = liqdem_main(static_cast<int>(argv.size()), argv.data(), runner_, streams);
    return {code, out.str(), err.str()};
  }
  CliRun remote(std::vector<std::string> args, bool terminal = false) {
    args.insert(args.begin(), {"--server", server_});
    return liqdem(std::move(args), terminal);
  }
  std::string write_case(const std::string& name, const nlohmann::json& case_json) {
    const auto file = folder_.path() / name;
    std::ofstream(file) << case_json.dump();
    return file.string();
  }

  TemporaryFolder folder_;
  service::testing::ScriptedCaseRunner runner_;
  std::unique_ptr<service::Daemon> daemon_;
  std::string server_;
  std::atomic<bool> interrupted_{false};
};

TEST_F(Cli, SubmitWaitStatusListAndFetch) {
  start_daemon();
  const auto case_file = write_case("case.json", scripted_case(30, 10, "cli"));
  const auto submitted = remote({"submit", case_file, "--wait", "--interval", "0.05"});
  EXPECT_EQ(submitted.exit_code, kExitOk) << submitted.err;
  EXPECT_NE(submitted.out.find("job 1 succeeded: 30 steps"), std::string::npos) << submitted.out;
  // Not a terminal: plain progress lines, no carriage returns.
  EXPECT_NE(submitted.err.find("job 1 running ["), std::string::npos) << submitted.err;
  EXPECT_EQ(submitted.err.find('\r'), std::string::npos);

  const auto status = remote({"--json", "status", "1"});
  EXPECT_EQ(status.exit_code, kExitOk);
  EXPECT_EQ(nlohmann::json::parse(status.out).at("state"), "succeeded");
  const auto list = remote({"--json", "list", "--state", "succeeded"});
  EXPECT_EQ(nlohmann::json::parse(list.out).at("total"), 1);
  EXPECT_NE(remote({"list"}).out.find("1 of 1 jobs"), std::string::npos);

  const auto fetched_file = folder_.path() / "fetched.h5";
  const auto fetched = remote({"fetch", "1", "-o", fetched_file.string()});
  EXPECT_EQ(fetched.exit_code, kExitOk) << fetched.err;
  EXPECT_EQ(read_text(fetched_file), read_text(folder_.path() / "data" / "results" / "1.h5"));
  EXPECT_FALSE(std::filesystem::exists(folder_.path() / "fetched.h5.partial"));
}

TEST_F(Cli, WaitShowsAProgressBarWithEtaOnATerminal) {
  start_daemon();
  const auto case_file = write_case("case.json", scripted_case(60, 10));
  const auto run = remote({"submit", case_file, "--wait", "--interval", "0.05"}, true);
  EXPECT_EQ(run.exit_code, kExitOk);
  EXPECT_NE(run.err.find("\rjob 1 running ["), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("ETA 0:0"), std::string::npos) << run.err;
}

TEST_F(Cli, WaitExitsOneWhenTheJobFailsOrIsCancelled) {
  start_daemon();
  auto failing = scripted_case(5, 1);
  failing["test"]["fail_at_step"] = 2;
  const auto failed = remote({"submit", write_case("fail.json", failing), "--wait"});
  EXPECT_EQ(failed.exit_code, kExitJobFailed);
  EXPECT_NE(failed.out.find("job 1 failed: scripted failure at step 2"), std::string::npos);

  EXPECT_EQ(remote({"submit", write_case("long.json", scripted_case(1000, 10))}).exit_code, kExitOk);
  ASSERT_TRUE(wait_until([&] {
    return nlohmann::json::parse(remote({"--json", "status", "2"}).out).at("state") == "running";
  }));
  const auto cancel = remote({"cancel", "2"});
  EXPECT_EQ(cancel.exit_code, kExitOk);
  EXPECT_EQ(cancel.out, "job 2 is stopping\n");
  const auto waited = remote({"wait", "2", "--interval", "0.05"});
  EXPECT_EQ(waited.exit_code, kExitJobFailed);
  EXPECT_EQ(waited.out, "job 2 cancelled\n");
}

TEST_F(Cli, RefusalsExitTwoAndAnUnreachableServerExitsThree) {
  start_daemon();
  const auto invalid = remote({"submit", write_case("bad.json", {{"test", {{"steps", -1}, {"x", 1}}}})});
  EXPECT_EQ(invalid.exit_code, kExitUsage);
  EXPECT_NE(invalid.err.find("/test/steps: expected an integer"), std::string::npos) << invalid.err;
  EXPECT_NE(invalid.err.find("/test/x: unknown key"), std::string::npos) << invalid.err;

  const auto unknown = remote({"status", "999"});
  EXPECT_EQ(unknown.exit_code, kExitUsage);
  EXPECT_EQ(unknown.err, "liqdem: no job 999\n");
  EXPECT_EQ(remote({"fetch", "999"}).exit_code, kExitUsage);

  // Nothing listens on loopback port 1.
  const auto unreachable = liqdem({"--server", "http://127.0.0.1:1", "list"});
  EXPECT_EQ(unreachable.exit_code, kExitUnreachable);
  EXPECT_NE(unreachable.err.find("cannot reach liqdemd at http://127.0.0.1:1"), std::string::npos);
}

TEST_F(Cli, UsageErrorsExitTwoAndHelpExitsZero) {
  EXPECT_EQ(liqdem({}).exit_code, kExitUsage);
  EXPECT_EQ(liqdem({"status", "abc"}).exit_code, kExitUsage);
  EXPECT_EQ(liqdem({"status", "0"}).exit_code, kExitUsage);
  EXPECT_EQ(liqdem({"submit", "/no/such/case.json"}).exit_code, kExitUsage);
  const auto help = liqdem({"--help"});
  EXPECT_EQ(help.exit_code, kExitOk);
  for (const auto* command : {"submit", "list", "status", "wait", "fetch", "cancel", "run",
                              "validate", "plot"}) {
    EXPECT_NE(help.out.find(command), std::string::npos) << command;
  }
  EXPECT_EQ(liqdem({"wait", "--help"}).exit_code, kExitOk);
}

TEST_F(Cli, TokenAndServerComeFromTheEnvironment) {
  auto config = loopback_config(folder_.path() / "data", 1);
  config.token = "s3cret";
  start_daemon(config);
  EXPECT_EQ(remote({"list"}).exit_code, kExitUsage) << "401 without the token";
  ::setenv("LIQDEM_SERVER", server_.c_str(), 1);
  ::setenv("LIQDEM_TOKEN", "s3cret", 1);
  const auto listed = liqdem({"--json", "list"});
  ::unsetenv("LIQDEM_SERVER");
  ::unsetenv("LIQDEM_TOKEN");
  EXPECT_EQ(listed.exit_code, kExitOk) << listed.err;
  EXPECT_EQ(nlohmann::json::parse(listed.out).at("total"), 0);
}

TEST_F(Cli, LocalValidateReportsEveryErrorWithItsPath) {
  EXPECT_EQ(liqdem({"validate", write_case("ok.json", scripted_case(1, 1))}).exit_code, kExitOk);
  const auto invalid = liqdem({"--json", "validate", write_case("bad.json", {{"test", {{"step_ms", 0}}}})});
  EXPECT_EQ(invalid.exit_code, kExitUsage);
  const auto report = nlohmann::json::parse(invalid.out);
  EXPECT_EQ(report.at("valid"), false);
  ASSERT_EQ(report.at("errors").size(), 2u);
  EXPECT_EQ(report.at("errors").at(0).at("path"), "/test/steps");
  EXPECT_EQ(report.at("errors").at(1).at("path"), "/test/step_ms");
}

TEST_F(Cli, LocalRunWritesTheResult) {
  const auto output = folder_.path() / "out.h5";
  const auto run = liqdem({"run", write_case("case.json", scripted_case(3, 1, "local")), "-o",
                           output.string()});
  EXPECT_EQ(run.exit_code, kExitOk) << run.err;
  EXPECT_NE(run.out.find("wrote " + output.string() + ": 3 steps"), std::string::npos) << run.out;
  EXPECT_EQ(nlohmann::json::parse(read_text(output)).at("tag"), "local");
  EXPECT_EQ(runner_.completed_runs("local"), 1);
}

TEST_F(Cli, LocalRunKeepsItsProgressInTheProgressFile) {
  const auto output = folder_.path() / "out.h5";
  const auto progress_file = folder_.path() / "progress.json";
  const auto run = liqdem({"run", write_case("case.json", scripted_case(3, 1, "local")), "-o",
                           output.string(), "--progress-file", progress_file.string()});
  EXPECT_EQ(run.exit_code, kExitOk) << run.err;
  const auto progress = read_progress_file(progress_file);
  ASSERT_TRUE(progress) << "no progress file, or not one: " << read_text(progress_file);
  EXPECT_EQ(progress->stage, "scripted");
  EXPECT_GT(progress->fraction, 0.0);
  EXPECT_LE(progress->fraction, 1.0);
  EXPECT_FALSE(std::filesystem::exists(progress_file.string() + ".writing")) << "renamed into place";
}

TEST_F(Cli, LocalRunFailureAndInterruptExitOne) {
  auto failing = scripted_case(5, 1);
  failing["test"]["fail_at_step"] = 1;
  const auto output = (folder_.path() / "out.h5").string();
  const auto failed = liqdem({"run", write_case("fail.json", failing), "-o", output});
  EXPECT_EQ(failed.exit_code, kExitJobFailed);
  EXPECT_NE(failed.err.find("run failed: scripted failure at step 1"), std::string::npos);
  interrupted_ = true;
  const auto cancelled = liqdem({"run", write_case("long.json", scripted_case(1000, 10)), "-o", output});
  EXPECT_EQ(cancelled.exit_code, kExitJobFailed);
  EXPECT_NE(cancelled.err.find("run cancelled"), std::string::npos);
}

TEST_F(Cli, LocalRunTakesARelativeStartFromResultFromTheCaseFolder) {
  std::filesystem::create_directories(folder_.path() / "dir");
  std::ofstream(folder_.path() / "dir" / "packed.h5") << "the packed specimen";
  auto continued = scripted_case(1, 1);
  continued["start_from"] = {{"result", "packed.h5"}};
  const auto output = folder_.path() / "out.h5";
  const auto run = liqdem({"run", write_case("dir/case.json", continued), "-o", output.string()});
  ASSERT_EQ(run.exit_code, kExitOk) << run.err;
  EXPECT_EQ(nlohmann::json::parse(read_text(output)).at("start_from"), "the packed specimen");
}

TEST_F(Cli, WaitKeepsPollingThroughADaemonRestart) {
  auto config = loopback_config(folder_.path() / "data", 1);
  start_daemon(config);
  config.port = daemon_->port();
  const auto submitted = remote({"--json", "submit", write_case("case.json", scripted_case(100, 10))});
  ASSERT_EQ(submitted.exit_code, kExitOk) << submitted.err;
  CliRun waited;
  std::thread waiter([&] { waited = remote({"wait", "1", "--interval", "0.05"}); });
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  daemon_.reset();  // a clean stop: the job goes back to the queue
  std::this_thread::sleep_for(std::chrono::milliseconds(700));
  start_daemon(config);
  waiter.join();
  EXPECT_EQ(waited.exit_code, kExitOk) << waited.err;
  EXPECT_NE(waited.out.find("job 1 succeeded"), std::string::npos) << waited.out;
  EXPECT_NE(waited.err.find("trying again for up to 60 s"), std::string::npos) << waited.err;
}

TEST_F(Cli, FetchOfADeletedResultSaysSoInsteadOfBlamingTheConnection) {
  start_daemon();
  ASSERT_EQ(remote({"submit", write_case("case.json", scripted_case(1, 1)), "--wait"}).exit_code, kExitOk);
  std::filesystem::remove(folder_.path() / "data" / "results" / "1.h5");
  const auto fetched = remote({"fetch", "1", "-o", (folder_.path() / "got.h5").string()});
  EXPECT_EQ(fetched.exit_code, kExitUsage);
  EXPECT_NE(fetched.err.find("no longer in the daemon's data folder"), std::string::npos) << fetched.err;
  EXPECT_EQ(fetched.err.find("cannot reach"), std::string::npos) << fetched.err;
}

TEST_F(Cli, PlotOfAFileThatIsNotAResultExitsOneWithTheReason) {
  const auto not_a_result = folder_.path() / "run.h5";
  std::ofstream(not_a_result) << "not HDF5";
  const auto plotted = liqdem({"plot", not_a_result.string(), "-o", (folder_.path() / "plots").string()});
  EXPECT_EQ(plotted.exit_code, kExitJobFailed);
  EXPECT_NE(plotted.err.find("run.h5"), std::string::npos) << plotted.err;
  EXPECT_EQ(liqdem({"plot", not_a_result.string(), "--format", "gif"}).exit_code, kExitUsage);
}

TEST(ProgressDisplay, DurationsAndBars) {
  EXPECT_EQ(format_duration(0), "0:00");
  EXPECT_EQ(format_duration(65.4), "1:05");
  EXPECT_EQ(format_duration(3723), "1:02:03");
  EXPECT_EQ(format_duration(-1), "?");
  EXPECT_EQ(progress_bar(0.25, 20), "[#####...............]  25%");
  EXPECT_EQ(progress_bar(1.5, 4), "[####] 100%");
}

TEST(ProgressDisplay, PlainLinesOnlyWhenTheStateChangesOrAnotherTenthIsDone) {
  std::ostringstream out;
  ProgressDisplay display(out, false, "job 7");
  display.update({"queued", 0, 0, "", std::nullopt});
  for (int i = 0; i <= 100; ++i) display.update({"running", i / 100.0, i * 0.01, "shear", 100.0 - i});
  display.update({"succeeded", 1, 1, "", std::nullopt});
  const auto text = out.str();
  // queued, running at 0..9 tenths and 10/10, succeeded: 1 + 11 + 1 lines.
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 13);
  const auto tenth_line = "job 7 running [###" + std::string(27, '.') + "]  10% shear t=0.1 s ETA 1:30";
  EXPECT_NE(text.find(tenth_line), std::string::npos)
      << text;
}

TEST_F(Cli, SweepSubmitWaitTableFetchAndCancel) {
  start_daemon();
  // The base is a file beside the sweep; submit puts it in.
  write_case("base.json", scripted_case(3, 1, "swept"));
  const auto sweep_file = write_case(
      "sweep.json", {{"base", "base.json"}, {"axes", {{{"pointer", "/test/steps"}, {"values", {2, 3, 4}}}}}});
  const auto submitted = remote({"sweep", "submit", sweep_file, "--wait", "--interval", "0.05"});
  EXPECT_EQ(submitted.exit_code, kExitOk) << submitted.err;
  EXPECT_NE(submitted.err.find("sweep 1: succeeded, 3 of 3 children finished (3 succeeded, 0 failed)"),
            std::string::npos) << submitted.err;
  EXPECT_EQ(runner_.completed_runs("swept"), 3);
  const auto csv = remote({"sweep", "table", "1", "--csv"});
  EXPECT_EQ(csv.exit_code, kExitOk);
  EXPECT_EQ(std::count(csv.out.begin(), csv.out.end(), '\n'), 4) << csv.out;
  EXPECT_NE(csv.out.find("\n2,3,4,succeeded"), std::string::npos) << csv.out;  // child 2: job 3, steps 4
  const auto folder = folder_.path() / "fetched";
  const auto fetched = remote({"sweep", "fetch", "1", "-o", folder.string()});
  EXPECT_EQ(fetched.exit_code, kExitOk) << fetched.err;
  EXPECT_EQ(nlohmann::json::parse(read_text(folder / "child-2.h5")).at("steps"), 4);
  EXPECT_TRUE(std::filesystem::exists(folder / "table.json"));

  const auto slow = write_case("slow.json", {{"base", scripted_case(400, 20, "slow")},
                                             {"axes", {{{"pointer", "/test/steps"}, {"values", {400, 401}}}}}});
  EXPECT_EQ(remote({"sweep", "submit", slow}).exit_code, kExitOk);
  const auto cancelled = remote({"sweep", "cancel", "2"});
  EXPECT_EQ(cancelled.exit_code, kExitOk) << cancelled.err;
  ASSERT_TRUE(wait_until([&] { return remote({"sweep", "status", "2"}).out.find("sweep 2: cancelled") == 0; }));
  EXPECT_EQ(remote({"sweep", "status", "9"}).exit_code, kExitUsage);
}

TEST_F(Cli, SweepRefusedWithPointersAndRunLocally) {
  const auto bad = write_case("bad.json", {{"base", scripted_case(3, 1)}, {"axes", {{{"pointer", "/test/steps"}, {"values", {2, -1}}}}}});
  const auto refused = liqdem({"sweep", "run", bad});
  EXPECT_EQ(refused.exit_code, kExitUsage);
  EXPECT_NE(refused.err.find("/axes/0/values/1: child 1 (steps = -1)"), std::string::npos) << refused.err;

  const auto sweep_file = write_case("local.json", {{"base", scripted_case(3, 1, "local")},
                                                    {"axes", {{{"pointer", "/test/steps"}, {"values", {2, 3, 4, 5}}}}}});
  const auto out = folder_.path() / "local";
  const auto ran = liqdem({"--json", "sweep", "run", sweep_file, "-o", out.string(), "--workers", "2"});
  EXPECT_EQ(ran.exit_code, kExitOk) << ran.err;
  EXPECT_EQ(runner_.completed_runs("local"), 4);
  EXPECT_LE(runner_.max_concurrent_runs(), 2);
  const auto table = nlohmann::json::parse(ran.out);
  ASSERT_EQ(table.at("rows").size(), 4u);
  EXPECT_EQ(table["rows"][3].at("state"), "succeeded");
  EXPECT_EQ(nlohmann::json::parse(read_text(out / "child-3.h5")).at("steps"), 5);
  EXPECT_TRUE(std::filesystem::exists(out / "table.csv"));
}

}  // namespace
}  // namespace liqdem::cli
