// The web view's routes on a real in-process daemon (scripted runner): its files and the
// browser libraries, the token rules, and the result views read from a running job's file.
#include <gtest/gtest.h>

#include "server/Daemon.hpp"
#include "tests/service/ScriptedCaseRunner.hpp"
#include "tests/service/ServiceTestSupport.hpp"

namespace liqdem::service {
namespace {

using namespace testing;

class WebRoutes : public ::testing::Test {
 protected:
  void SetUp() override {
    config_ = loopback_config(folder_.path() / "data", 1);
    std::filesystem::create_directories(web_ / "js");
    std::ofstream(web_ / "index.html") << "<title>liqdem</title>";
    std::ofstream(web_ / "js" / "app.js") << "export const answer = 42;";
    std::filesystem::create_directories(libraries_ / "chart.js");
    std::ofstream(libraries_ / "chart.js" / "chart.min.js") << "var Chart = {};";
    std::ofstream(folder_.path() / "secret.txt") << "not for the web";
    config_.web_dir = web_;
    config_.script_libraries = libraries_;
  }
  // The stand-in readers answer from the file's text, so a test sees which file was read.
  void start() {
    ResultViewReaders readers;
    readers.contents = [](const std::filesystem::path& file) {
      return nlohmann::json{{"file", read_text(file)}};
    };
    readers.particles = [](const std::filesystem::path& file, std::optional<std::size_t> k) {
      if (k && *k > 0) throw std::out_of_range("no snapshot " + std::to_string(*k));
      return nlohmann::json{{"file", read_text(file)}};
    };
    daemon_ = std::make_unique<Daemon>(
        config_, runner_,
        [](const std::filesystem::path& file, const std::string&) {
          return nlohmann::json{{"file", read_text(file)}};
        },
        readers);
    client_ = std::make_unique<httplib::Client>("127.0.0.1", daemon_->port());
    client_->set_read_timeout(5);
  }
  httplib::Result get(const std::string& path) { return client_->Get(path.c_str()); }

  TemporaryFolder folder_;
  std::filesystem::path web_ = folder_.path() / "web";
  std::filesystem::path libraries_ = folder_.path() / "javascript";
  ScriptedCaseRunner runner_;
  DaemonConfig config_;
  std::unique_ptr<Daemon> daemon_;
  std::unique_ptr<httplib::Client> client_;
};

TEST_F(WebRoutes, ThePageItsModulesAndTheLibrariesAreServedWithTheirTypes) {
  start();
  const auto page = get("/");
  ASSERT_TRUE(page);
  EXPECT_EQ(page->status, 200);
  EXPECT_EQ(page->body, "<title>liqdem</title>");
  EXPECT_EQ(page->get_header_value("Content-Type"), "text/html; charset=utf-8");
  const auto module = get("/web/js/app.js");
  ASSERT_TRUE(module);
  EXPECT_EQ(module->status, 200);
  EXPECT_EQ(module->body, "export const answer = 42;");
  // A browser runs a module only with a JavaScript type.
  EXPECT_NE(module->get_header_value("Content-Type").find("javascript"), std::string::npos);
  const auto library = get("/lib/chart.js/chart.min.js");
  ASSERT_TRUE(library);
  EXPECT_EQ(library->status, 200);
  EXPECT_EQ(library->body, "var Chart = {};");
  EXPECT_EQ(get("/lib/three/three.min.js")->status, 404);
}

TEST_F(WebRoutes, NothingOutsideTheWebFolderIsServed) {
  start();
  for (const auto* path : {"/web/../secret.txt", "/web/%2e%2e/secret.txt", "/web/js/../../secret.txt"}) {
    const auto response = get(path);
    ASSERT_TRUE(response) << path;
    EXPECT_EQ(response->status, 404) << path;
    EXPECT_EQ(response->body.find("not for the web"), std::string::npos) << path;
  }
}

TEST_F(WebRoutes, WithATokenThePageIsServedButItsDataNeedsTheToken) {
  config_.token = "s3cret";
  start();
  EXPECT_EQ(get("/")->status, 200);
  EXPECT_EQ(get("/web/js/app.js")->status, 200);
  httplib::Client right("127.0.0.1", daemon_->port());
  right.set_bearer_token_auth("s3cret");
  const auto id = submit_ok(right, scripted_case(1, 1));
  EXPECT_EQ(get("/v1/jobs/" + std::to_string(id) + "/contents")->status, 401);
  EXPECT_EQ(get("/v1/jobs/" + std::to_string(id) + "/particles")->status, 401);
  EXPECT_EQ(get_json(right, "/v1/jobs/" + std::to_string(id) + "/contents").status, 200);
}

TEST_F(WebRoutes, ARunningJobIsReadFromTheFileItIsWriting) {
  start();
  const auto id = submit_ok(*client_, scripted_case(400, 10));  // 4 s, cancelled below
  ASSERT_TRUE(wait_until([&] { return job_state(*client_, id) == "running"; }));
  const auto base = "/v1/jobs/" + std::to_string(id);
  // The scripted run writes its file only at the end: until then there is nothing to read.
  EXPECT_EQ(get_json(*client_, base + "/series?name=ru").status, 409);
  EXPECT_EQ(get_json(*client_, base + "/particles").status, 409);
  const auto bare = get_json(*client_, base + "/contents");
  EXPECT_EQ(bare.status, 200);
  EXPECT_EQ(bare.body.at("case"), scripted_case(400, 10));
  EXPECT_EQ(bare.body.at("series"), nlohmann::json::array());
  // Where a run writes as it goes, the views read what it has written so far.
  std::ofstream(folder_.path() / "data" / "results" / "running" / (std::to_string(id) + ".h5"))
      << "partial";
  const auto series = get_json(*client_, base + "/series?name=ru");
  EXPECT_EQ(series.status, 200);
  EXPECT_EQ(series.body.at("file"), "partial");
  const auto contents = get_json(*client_, base + "/contents");
  EXPECT_EQ(contents.body.at("file"), "partial");
  EXPECT_EQ(contents.body.at("case"), scripted_case(400, 10));
  EXPECT_EQ(get_json(*client_, base + "/particles?snapshot=0").body.at("file"), "partial");
  EXPECT_EQ(get_json(*client_, base + "/particles?snapshot=1").status, 404);
  EXPECT_EQ(get_json(*client_, base + "/particles?snapshot=x").status, 400);
  EXPECT_EQ(get_json(*client_, base + "/particles?snapshot=-1").status, 400);
  // A run that ends publishes its file before its job's state says succeeded: in that moment
  // the views read the published file (a 409 there failed a fresh-clone CI).
  const auto results = folder_.path() / "data" / "results";
  std::filesystem::rename(results / "running" / (std::to_string(id) + ".h5"), results / (std::to_string(id) + ".h5"));
  std::ofstream(results / (std::to_string(id) + ".h5")) << "published";
  EXPECT_EQ(job_state(*client_, id), "running");
  EXPECT_EQ(get_json(*client_, base + "/series?name=ru").body.at("file"), "published");
  EXPECT_EQ(get_json(*client_, base + "/contents").body.at("file"), "published");
  std::filesystem::remove(results / (std::to_string(id) + ".h5"));
  EXPECT_EQ(post_json(*client_, base + "/cancel", nlohmann::json::object()).status, 202);
  ASSERT_TRUE(wait_until([&] { return job_state(*client_, id) == "cancelled"; }));
  EXPECT_EQ(get_json(*client_, base + "/particles").status, 409);
}

TEST_F(WebRoutes, ASucceededJobIsReadFromItsResult) {
  start();
  const auto id = submit_ok(*client_, scripted_case(2, 1));
  ASSERT_TRUE(wait_until([&] { return job_state(*client_, id) == "succeeded"; }));
  const auto particles = get_json(*client_, "/v1/jobs/" + std::to_string(id) + "/particles");
  EXPECT_EQ(particles.status, 200);
  EXPECT_NE(particles.body.at("file").get<std::string>().find("\"steps\":2"), std::string::npos);
  EXPECT_EQ(get_json(*client_, "/v1/jobs/999/contents").status, 404);
}

}  // namespace
}  // namespace liqdem::service
