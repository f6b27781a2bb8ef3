// The HTTP API of a real in-process daemon over loopback, with the scripted runner standing in
// for the core.
#include <fstream>
#include <set>
#include <sstream>

#include <gtest/gtest.h>

#include "server/Daemon.hpp"
#include "tests/service/ScriptedCaseRunner.hpp"
#include "tests/service/ServiceTestSupport.hpp"

namespace liqdem::service {
namespace {

using namespace testing;

class HttpApi : public ::testing::Test {
 protected:
  void start(DaemonConfig config, SeriesReader series_reader = read_result_series) {
    daemon_ = std::make_unique<Daemon>(config, runner_, std::move(series_reader));
    client_ = std::make_unique<httplib::Client>("127.0.0.1", daemon_->port());
    client_->set_read_timeout(5);
  }
  void SetUp() override { config_ = loopback_config(folder_.path() / "data", 2); }
  // Polls the job until it has finished, bounded.
  nlohmann::json finished_job(JobId id) {
    nlohmann::json job;
    const bool finished = wait_until([&] {
      job = get_json(*client_, "/v1/jobs/" + std::to_string(id)).body;
      return is_finished_state(job.at("state"));
    });
    EXPECT_TRUE(finished) << "job " << id << " did not finish: " << job.dump();
    return job;
  }

  TemporaryFolder folder_;
  ScriptedCaseRunner runner_;
  DaemonConfig config_;
  std::unique_ptr<Daemon> daemon_;
  std::unique_ptr<httplib::Client> client_;
};

TEST_F(HttpApi, SubmitPollAndFetchAResult) {
  start(config_);
  const auto submitted = client_->Post("/v1/jobs", scripted_case(40, 20, "fetch").dump(),
                                       "application/json");
  ASSERT_TRUE(submitted);
  ASSERT_EQ(submitted->status, 201) << submitted->body;
  const auto body = nlohmann::json::parse(submitted->body);
  const JobId id = body.at("id");
  EXPECT_EQ(body.at("url"), "/v1/jobs/" + std::to_string(id));
  EXPECT_EQ(submitted->get_header_value("Location"), body.at("url"));

  // The job takes 0.8 s and reports progress every 0.25 s, so polls see it part-way.
  bool saw_partial_progress = false;
  nlohmann::json job;
  ASSERT_TRUE(wait_until([&] {
    job = get_json(*client_, "/v1/jobs/" + std::to_string(id)).body;
    const double progress = job.at("progress");
    if (job.at("state") == "running" && progress > 0 && progress < 1) {
      saw_partial_progress = true;
      EXPECT_GT(job.at("simulated_time").get<double>(), 0.0);
      EXPECT_GT(job.at("eta_seconds").get<double>(), 0.0);
      EXPECT_EQ(job.at("stage"), "scripted");
    }
    return is_finished_state(job.at("state"));
  }));
  EXPECT_TRUE(saw_partial_progress);
  ASSERT_EQ(job.at("state"), "succeeded") << job.dump();
  EXPECT_EQ(job.at("progress"), 1.0);
  EXPECT_DOUBLE_EQ(job.at("simulated_time").get<double>(), 0.04) << "where the run ended";
  EXPECT_EQ(job.at("summary").at("steps"), 40);
  EXPECT_EQ(job.at("attempts"), 1);
  EXPECT_EQ(job.at("result_url"), "/v1/jobs/" + std::to_string(id) + "/result");

  const auto result = client_->Get(job.at("result_url").get<std::string>().c_str());
  ASSERT_TRUE(result);
  EXPECT_EQ(result->status, 200);
  EXPECT_EQ(result->get_header_value("Content-Type"), "application/x-hdf5");
  EXPECT_EQ(result->body,
            read_text(config_.data_dir / "results" / (std::to_string(id) + ".h5")));
  EXPECT_EQ(nlohmann::json::parse(result->body).at("tag"), "fetch");
  // The run's files moved out of results/running together, still naming each other.
  EXPECT_EQ(read_text(config_.data_dir / "results" / (std::to_string(id) + ".xmf")),
            std::to_string(id) + ".h5");
  EXPECT_TRUE(std::filesystem::is_empty(config_.data_dir / "results" / "running"));
}

TEST_F(HttpApi, InvalidCaseGets400WithEveryErrorAndItsPath) {
  start(config_);
  const nlohmann::json invalid{
      {"test", {{"steps", 0}, {"step_ms", 5000}, {"colour", "red"}}},
      {"start_from", {{"result", "/etc/passwd"}}}};
  const auto response = post_json(*client_, "/v1/jobs", invalid);
  ASSERT_EQ(response.status, 400);
  std::set<std::string> paths;
  for (const auto& error : response.body.at("errors")) {
    paths.insert(error.at("path"));
    EXPECT_FALSE(error.at("message").get<std::string>().empty());
  }
  EXPECT_EQ(paths, (std::set<std::string>{"/test/steps", "/test/step_ms", "/test/colour",
                                          "/start_from/result"}));
  EXPECT_EQ(get_json(*client_, "/v1/jobs").body.at("total"), 0) << "nothing was queued";
}

TEST_F(HttpApi, BodyThatIsNotAJsonObjectGets400) {
  start(config_);
  const auto not_json = client_->Post("/v1/jobs", "{\"test\": ", "application/json");
  ASSERT_TRUE(not_json);
  EXPECT_EQ(not_json->status, 400);
  EXPECT_EQ(nlohmann::json::parse(not_json->body).at("errors").at(0).at("path"), "");
  EXPECT_EQ(post_json(*client_, "/v1/jobs", nlohmann::json::array()).status, 400);
}

TEST_F(HttpApi, StartFromAnUnknownJobGets400) {
  start(config_);
  auto case_json = scripted_case(1, 1);
  case_json["start_from"] = {{"job", "41"}};
  const auto response = post_json(*client_, "/v1/jobs", case_json);
  ASSERT_EQ(response.status, 400);
  EXPECT_EQ(response.body.at("errors").at(0).at("path"), "/start_from/job");
  EXPECT_EQ(response.body.at("errors").at(0).at("message"), "no job \"41\"");
}

TEST_F(HttpApi, OversizeBodiesGet413AndTheDaemonKeepsServing) {
  config_.max_body_bytes = 4096;
  start(config_);
  nlohmann::json big = scripted_case(1, 1);
  big["padding"] = std::string(5000, 'x');
  const auto announced = post_json(*client_, "/v1/jobs", big);
  EXPECT_EQ(announced.status, 413);
  EXPECT_NE(announced.body.at("error").get<std::string>().find("4096"), std::string::npos);

  // A chunked body announces no length; the server counts while reading it.
  const std::string text = big.dump();
  httplib::Client chunked_client("127.0.0.1", daemon_->port());
  const auto chunked = chunked_client.Post(
      "/v1/jobs",
      [&](std::size_t offset, httplib::DataSink& sink) {
        if (offset < text.size()) {
          sink.write(text.data() + offset, std::min<std::size_t>(1000, text.size() - offset));
        } else {
          sink.done();
        }
        return true;
      },
      "application/json");
  ASSERT_TRUE(chunked);
  EXPECT_EQ(chunked->status, 413);
  EXPECT_EQ(get_json(chunked_client, "/v1/health").status, 200);

  EXPECT_EQ(get_json(*client_, "/v1/health").status, 200);
  EXPECT_EQ(get_json(*client_, "/v1/jobs").body.at("total"), 0);
}

TEST_F(HttpApi, UnknownJobsAndRoutesGet404) {
  start(config_);
  for (const std::string path : {"/v1/jobs/999", "/v1/jobs/999/result",
                                 "/v1/jobs/999/series?name=ru",
                                 "/v1/jobs/99999999999999999999999"}) {
    const auto response = get_json(*client_, path);
    EXPECT_EQ(response.status, 404) << path;
    EXPECT_NE(response.body.at("error").get<std::string>().find("no job"), std::string::npos);
  }
  EXPECT_EQ(post_json(*client_, "/v1/jobs/999/cancel", nlohmann::json::object()).status, 404);
  const auto route = get_json(*client_, "/v1/nothing");
  EXPECT_EQ(route.status, 404);
  EXPECT_EQ(route.body.at("error"), "no route GET /v1/nothing");
}

TEST_F(HttpApi, ResultOfAnUnfinishedJobGets409) {
  start(config_);
  const auto id = submit_ok(*client_, scripted_case(200, 10));
  const auto response = get_json(*client_, "/v1/jobs/" + std::to_string(id) + "/result");
  EXPECT_EQ(response.status, 409);
}

TEST_F(HttpApi, ListFiltersByStateAndRejectsBadParameters) {
  config_.workers = 1;
  start(config_);
  const auto running = submit_ok(*client_, scripted_case(300, 10));
  for (int i = 0; i < 3; ++i) submit_ok(*client_, scripted_case(1, 1));
  ASSERT_TRUE(wait_until([&] { return job_state(*client_, running) == "running"; }));
  const auto queued = get_json(*client_, "/v1/jobs?state=queued&limit=2&offset=0").body;
  EXPECT_EQ(queued.at("total"), 3);
  EXPECT_EQ(queued.at("jobs").size(), 2u);
  EXPECT_EQ(queued.at("jobs").at(0).at("id"), 4);
  EXPECT_EQ(queued.at("limit"), 2);
  EXPECT_EQ(get_json(*client_, "/v1/jobs?state=running").body.at("jobs").at(0).at("id"), running);
  EXPECT_EQ(get_json(*client_, "/v1/jobs?state=bogus").status, 400);
  EXPECT_EQ(get_json(*client_, "/v1/jobs?limit=0").status, 400);
  EXPECT_EQ(get_json(*client_, "/v1/jobs?offset=-1").status, 400);
  EXPECT_EQ(get_json(*client_, "/v1/jobs?limit=ten").status, 400);
}

TEST_F(HttpApi, TokenIsRequiredWhenConfigured) {
  config_.token = "s3cret";
  start(config_);
  EXPECT_EQ(get_json(*client_, "/v1/jobs").status, 401);
  EXPECT_EQ(post_json(*client_, "/v1/jobs", scripted_case(1, 1)).status, 401);
  httplib::Client wrong("127.0.0.1", daemon_->port());
  wrong.set_bearer_token_auth("s3cres");
  EXPECT_EQ(get_json(wrong, "/v1/jobs").status, 401);
  httplib::Client right("127.0.0.1", daemon_->port());
  right.set_bearer_token_auth("s3cret");
  EXPECT_EQ(get_json(right, "/v1/jobs").status, 200);
  EXPECT_EQ(post_json(right, "/v1/jobs", scripted_case(1, 1)).status, 201);
  EXPECT_EQ(get_json(*client_, "/v1/health").status, 200) << "health needs no token";
}

TEST_F(HttpApi, ListeningBeyondLoopbackWithoutATokenIsRefusedBeforeBinding) {
  config_.listen = "0.0.0.0";
  try {
    Daemon daemon(config_, runner_);
    FAIL() << "the daemon started on 0.0.0.0 without a token";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("--token"), std::string::npos) << error.what();
  }
}

TEST_F(HttpApi, ResultDownloadCannotReachFilesOutsideTheDataFolder) {
  start(config_);
  const auto id = submit_ok(*client_, scripted_case(1, 1));
  ASSERT_EQ(finished_job(id).at("state"), "succeeded");
  const auto secret = folder_.path() / "secret.txt";
  std::ofstream(secret) << "not for download";
  const auto result = config_.data_dir / "results" / (std::to_string(id) + ".h5");
  std::filesystem::remove(result);
  std::filesystem::create_symlink(secret, result);
  const auto response = client_->Get(("/v1/jobs/" + std::to_string(id) + "/result").c_str());
  ASSERT_TRUE(response);
  EXPECT_EQ(response->status, 403);
  EXPECT_EQ(response->body.find("not for download"), std::string::npos);
}

TEST_F(HttpApi, SeriesAreReadFromTheResultFileByTheReader) {
  // The reader stands in for the core's: it answers "steps" from the scripted result file.
  start(config_, [](const std::filesystem::path& file, const std::string& name) {
    const auto result = nlohmann::json::parse(read_text(file));
    if (name != "steps") throw std::invalid_argument("no series " + name + "; the file has: steps");
    return nlohmann::json{{"name", name}, {"values", {result.at("steps")}}};
  });
  const auto id = submit_ok(*client_, scripted_case(3, 1));
  ASSERT_EQ(finished_job(id).at("state"), "succeeded");
  const auto base = "/v1/jobs/" + std::to_string(id) + "/series";
  const auto series = get_json(*client_, base + "?name=steps");
  EXPECT_EQ(series.status, 200);
  EXPECT_EQ(series.body.at("values"), nlohmann::json::array({3}));
  EXPECT_EQ(get_json(*client_, base + "?name=ru").status, 404);
  EXPECT_EQ(get_json(*client_, base).status, 400);
  const auto queued = submit_ok(*client_, scripted_case(300, 10));
  EXPECT_EQ(get_json(*client_, "/v1/jobs/" + std::to_string(queued) + "/series?name=steps").status, 409);
}

TEST_F(HttpApi, HealthReportsWorkersAndCounts) {
  start(config_);
  const auto id = submit_ok(*client_, scripted_case(1, 1));
  ASSERT_EQ(finished_job(id).at("state"), "succeeded");
  const auto health = get_json(*client_, "/v1/health");
  EXPECT_EQ(health.status, 200);
  EXPECT_EQ(health.body.at("status"), "ok");
  EXPECT_EQ(health.body.at("workers"), 2);
  EXPECT_EQ(health.body.at("jobs").at("succeeded"), 1);
  EXPECT_EQ(health.body.at("jobs").at("queued"), 0);
}

}  // namespace
}  // namespace liqdem::service
