// Sweeps through the daemon (real queue, workers and HTTP; scripted runs): shared specimens
// packed once per seed with the children chained to them, the table's rows mapped to the right
// results, errors with pointers, cancel and failure propagation, and the schema migration.
#include <gtest/gtest.h>

#include "server/Daemon.hpp"
#include "server/queue/JobQueue.hpp"
#include "server/queue/SqliteDatabase.hpp"
#include "tests/service/ScriptedCaseRunner.hpp"
#include "tests/service/ServiceTestSupport.hpp"

namespace liqdem::service {
namespace {

using namespace testing;
using nlohmann::json;

// Scripted results are JSON text; this stand-in for the HDF5 diagnostics reports the scripted
// step count as N_L (4 steps: not liquefied), so a row shows whether it read its own result.
json scripted_diagnostics(const std::filesystem::path& file) {
  const auto result = json::parse(read_text(file));
  const int steps = result.at("steps");
  return {{"shear/cycles_to_liquefaction", steps == 4 ? -1.0 : double(steps)},
          {"shear/max_pore_pressure_ratio", steps == 4 ? 0.5 : 0.96},
          {"shear/max_double_amplitude_strain", 0.01 * steps},
          {"wall_time_s", 0.25}};
}

// A scripted case shaped like a real one: a packing and a stress-controlled torsion stage.
json staged_case(int steps, int step_ms) {
  auto c = scripted_case(steps, step_ms);
  c["scene"] = {{"particles", {{"density", 2650}, {"lattice", json::object()}, {"radius", json::object()}, {"seed", 1}}}};
  c["stages"] = {{{"type", "packing"}, {"name", "pack"}},
                 {{"type", "torsion_shear"}, {"name", "shear"},
                  {"control", {{"mode", "stress"}, {"cyclic_stress_ratio", 0.2}, {"cycles", 20}}}}};
  return c;
}

class SweepApi : public ::testing::Test {
 protected:
  void SetUp() override {
    daemon_ = std::make_unique<Daemon>(
        loopback_config(folder_.path() / "data", 2), runner_,
        [](const std::filesystem::path&, const std::string& name) { return json{{"name", name}}; },
        ResultViewReaders{}, scripted_diagnostics);
    client_ = std::make_unique<httplib::Client>("127.0.0.1", daemon_->port());
  }

  json wait_finished(std::int64_t id) {
    json status;
    EXPECT_TRUE(wait_until([&] {
      status = get_json(*client_, "/v1/sweeps/" + std::to_string(id)).body;
      return status.at("state") != "queued" && status.at("state") != "running";
    }, std::chrono::seconds(20)));
    return status;
  }

  TemporaryFolder folder_;
  ScriptedCaseRunner runner_;
  std::unique_ptr<Daemon> daemon_;
  std::unique_ptr<httplib::Client> client_;
};

TEST_F(SweepApi, ChildrenOfOneSeedShareOneSpecimenAndStartFromIt) {
  const json sweep{{"base", staged_case(2, 1)},
                   {"axes", {{{"pointer", "/stages/1/control/cyclic_stress_ratio"}, {"values", {0.2, 0.25, 0.3}}},
                             {{"pointer", "/scene/particles/seed"}, {"values", {1, 2}}}}}};
  const auto created = post_json(*client_, "/v1/sweeps", sweep);
  ASSERT_EQ(created.status, 201) << created.body.dump();
  EXPECT_EQ(created.body.at("children"), 6);
  EXPECT_EQ(created.body.at("preparations"), 2);
  const auto status = wait_finished(created.body.at("id"));
  EXPECT_EQ(status.at("state"), "succeeded") << status.dump();
  EXPECT_EQ(status.at("children").at("succeeded"), 6);
  EXPECT_EQ(status.at("preparations").at("succeeded"), 2);
  EXPECT_EQ(status.at("progress"), 1.0);
  EXPECT_EQ(runner_.completed_runs(""), 8);  // two packings, six shears; not twelve runs
  const auto& preparations = created.body.at("jobs").at("preparations");
  const auto& children = created.body.at("jobs").at("children");
  for (std::size_t i = 0; i < children.size(); ++i) {
    const auto job = get_json(*client_, "/v1/jobs/" + std::to_string(children[i].get<int>())).body;
    // Product order, the first axis slowest: seed 1 is children 0, 2, 4.
    EXPECT_EQ(job.at("depends_on"), preparations[i % 2]) << i;
  }
}

TEST_F(SweepApi, TableGivesEachChildItsValuesAndDiagnosticsAsJsonAndCsv) {
  auto base = scripted_case(2, 1);
  base["stages"] = {{{"type", "torsion_shear"}, {"name", "shear"},
                     {"control", {{"mode", "stress"}, {"cyclic_stress_ratio", 0.2}, {"cycles", 20}}}}};
  const json sweep{{"base", base},
                   {"combine", "zip"},
                   {"axes", {{{"name", "csr"}, {"pointer", "/stages/0/control/cyclic_stress_ratio"}, {"values", {0.3, 0.25, 0.2}}},
                             {{"pointer", "/test/steps"}, {"values", {2, 3, 4}}}}}};
  const auto created = post_json(*client_, "/v1/sweeps", sweep);
  ASSERT_EQ(created.status, 201) << created.body.dump();
  EXPECT_EQ(created.body.at("preparations"), 0);
  const std::string url = "/v1/sweeps/" + std::to_string(created.body.at("id").get<int>());
  EXPECT_EQ(wait_finished(created.body.at("id")).at("state"), "succeeded");
  const auto table = get_json(*client_, url + "/table");
  ASSERT_EQ(table.status, 200);
  const auto& rows = table.body.at("rows");
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[0].at("values"), (json{{"csr", 0.3}, {"steps", 2}}));
  EXPECT_EQ(rows[0].at("cycles_to_liquefaction"), 2.0);
  EXPECT_EQ(rows[1].at("cycles_to_liquefaction"), 3.0);
  EXPECT_EQ(rows[2].at("cycles_to_liquefaction"), "not liquefied");
  EXPECT_EQ(rows[2].at("max_pore_pressure_ratio"), 0.5);
  EXPECT_EQ(rows[2].at("cycles_applied"), 20);
  EXPECT_EQ(rows[1].at("wall_seconds"), 0.25);
  EXPECT_EQ(table.body.at("curve").at("fit").at("points"), 2);
  const auto csv = client_->Get((url + "/table?format=csv").c_str());
  ASSERT_TRUE(csv);
  EXPECT_EQ(csv->status, 200);
  EXPECT_EQ(csv->get_header_value("Content-Type"), "text/csv");
  EXPECT_EQ(std::count(csv->body.begin(), csv->body.end(), '\n'), 4) << csv->body;
  EXPECT_EQ(csv->body.substr(0, csv->body.find('\n')),
            "child,job,csr,steps,state,cyclic_stress_ratio,cycles_applied,liquefied,cycles_to_liquefaction,"
            "max_pore_pressure_ratio,max_double_amplitude_strain,wall_seconds,error");
  EXPECT_EQ(get_json(*client_, url + "/table?format=xml").status, 400);
  const auto list = get_json(*client_, "/v1/sweeps");
  EXPECT_EQ(list.body.at("total"), 1);
}

TEST_F(SweepApi, InvalidSweepIsRefusedWithPointersAndQueuesNothing) {
  json sweep{{"base", scripted_case(2, 1)},
             {"axes", {{{"pointer", "/test/steps"}, {"values", {3, 0}}}, {{"pointer", "/test/nothing/here"}, {"values", {1}}}}}};
  auto refused = post_json(*client_, "/v1/sweeps", sweep);
  ASSERT_EQ(refused.status, 400);
  std::set<std::string> paths;
  for (const auto& e : refused.body.at("errors")) paths.insert(e.at("path"));
  EXPECT_TRUE(paths.count("/axes/1/pointer")) << refused.body.dump();
  sweep["axes"].erase(1);
  refused = post_json(*client_, "/v1/sweeps", sweep);
  ASSERT_EQ(refused.status, 400);
  ASSERT_EQ(refused.body.at("errors").size(), 1u) << refused.body.dump();
  EXPECT_EQ(refused.body["errors"][0].at("path"), "/axes/0/values/1");
  EXPECT_NE(refused.body["errors"][0].at("message").get<std::string>().find("child 1 (steps = 0)"), std::string::npos);
  sweep["base"] = "base.json";
  EXPECT_EQ(post_json(*client_, "/v1/sweeps", sweep).body.at("errors")[0].at("path"), "/base");
  sweep["base"] = scripted_case(2, 1);
  sweep["axes"][0]["values"] = {3, 4};
  sweep["start_from"] = {{"job", "99"}};
  EXPECT_EQ(post_json(*client_, "/v1/sweeps", sweep).body.at("errors")[0].at("path"), "/start_from/job");
  EXPECT_EQ(get_json(*client_, "/v1/jobs").body.at("total"), 0);
  EXPECT_EQ(get_json(*client_, "/v1/sweeps/1").status, 404);
}

TEST_F(SweepApi, CancelStopsEveryChildAndTheSweepEndsCancelled) {
  const json sweep{{"base", staged_case(400, 20)},
                   {"axes", {{{"pointer", "/stages/1/control/cyclic_stress_ratio"}, {"values", {0.2, 0.25, 0.3}}}}}};
  const auto created = post_json(*client_, "/v1/sweeps", sweep);
  ASSERT_EQ(created.status, 201);
  const std::string url = "/v1/sweeps/" + std::to_string(created.body.at("id").get<int>());
  ASSERT_TRUE(wait_until([&] { return get_json(*client_, url).body.at("preparations").at("running") == 1; }));
  const auto cancelled = post_json(*client_, url + "/cancel", json::object());
  EXPECT_EQ(cancelled.status, 202);
  const auto status = wait_finished(created.body.at("id"));
  EXPECT_EQ(status.at("state"), "cancelled");
  EXPECT_EQ(status.at("children").at("cancelled"), 3) << status.dump();
  EXPECT_EQ(status.at("preparations").at("cancelled"), 1);
  EXPECT_EQ(runner_.completed_runs(""), 0);
}

TEST_F(SweepApi, AFailedSpecimenFailsItsChildrenNamingIt) {
  auto base = staged_case(3, 1);
  base["test"]["fail_at_step"] = 2;
  const json sweep{{"base", base},
                   {"axes", {{{"pointer", "/stages/1/control/cyclic_stress_ratio"}, {"values", {0.2, 0.3}}}}}};
  const auto created = post_json(*client_, "/v1/sweeps", sweep);
  ASSERT_EQ(created.status, 201);
  const auto status = wait_finished(created.body.at("id"));
  EXPECT_EQ(status.at("state"), "failed");
  EXPECT_EQ(status.at("children").at("failed"), 2);
  const auto table = get_json(*client_, "/v1/sweeps/" + std::to_string(created.body.at("id").get<int>()) + "/table");
  const std::string expected = "starts from job " + std::to_string(created.body["jobs"]["preparations"][0].get<int>());
  EXPECT_EQ(table.body["rows"][1].at("error").get<std::string>().rfind(expected, 0), 0u) << table.body.dump();
}

TEST(SweepMigration, AVersionOneDatabaseKeepsItsJobsAndGainsSweeps) {
  TemporaryFolder folder;
  const auto file = folder.path() / "jobs.sqlite";
  {
    SqliteDatabase old(file, std::chrono::milliseconds(1000));
    // The version-1 schema, as a daemon before sweeps created it.
    old.execute(R"sql(
      CREATE TABLE jobs (
        id INTEGER PRIMARY KEY AUTOINCREMENT, case_json TEXT NOT NULL,
        state TEXT NOT NULL DEFAULT 'queued'
          CHECK (state IN ('queued','running','succeeded','failed','cancelled')),
        progress REAL NOT NULL DEFAULT 0, simulated_time REAL NOT NULL DEFAULT 0,
        stage TEXT NOT NULL DEFAULT '', particle_steps_per_second REAL NOT NULL DEFAULT 0,
        eta_seconds REAL, error TEXT NOT NULL DEFAULT '', depends_on INTEGER REFERENCES jobs(id),
        attempts INTEGER NOT NULL DEFAULT 0, cancel_requested INTEGER NOT NULL DEFAULT 0,
        summary_json TEXT, created_at TEXT NOT NULL, started_at TEXT, finished_at TEXT);
      CREATE INDEX jobs_by_state ON jobs(state, id);
      CREATE INDEX jobs_by_dependency ON jobs(depends_on);
      INSERT INTO jobs(case_json, created_at) VALUES('{"test":{"steps":1}}', '2026-01-01T00:00:00Z');
      PRAGMA user_version=1;
    )sql");
  }
  JobQueue queue(file);
  ASSERT_TRUE(queue.find(1));
  EXPECT_EQ(queue.find(1)->state, JobState::queued);
  SweepStore sweeps(file);
  EXPECT_EQ(sweeps.count(), 0);
  EXPECT_TRUE(sweeps.members(1).empty());
  SqliteDatabase check(file, std::chrono::milliseconds(1000));
  auto version = check.prepare("PRAGMA user_version");
  version.step();
  EXPECT_EQ(version.column_int(0), 4);
  JobQueue again(file);  // opening a current database changes nothing
  EXPECT_EQ(again.count(std::nullopt), 1);
}

}  // namespace
}  // namespace liqdem::service
