// server/openapi.json against the server: every registered route is documented, every
// documented operation is a route, and each answers with a status the document lists.
#include <cctype>
#include <set>

#include <gtest/gtest.h>

#include "server/Daemon.hpp"
#include "server/http/OpenApiDocument.hpp"
#include "tests/service/ScriptedCaseRunner.hpp"
#include "tests/service/ServiceTestSupport.hpp"

namespace liqdem::service {
namespace {

using namespace testing;

std::string with_case(std::string text, int (*convert)(int)) {
  for (auto& c : text) c = static_cast<char>(convert(static_cast<unsigned char>(c)));
  return text;
}

std::set<std::pair<std::string, std::string>> documented_operations(const nlohmann::json& doc) {
  std::set<std::pair<std::string, std::string>> operations;
  for (const auto& [path, item] : doc.at("paths").items()) {
    for (const auto& [method, operation] : item.items()) {
      if (method != "parameters") operations.insert({with_case(method, ::toupper), path});
    }
  }
  return operations;
}

class OpenApi : public ::testing::Test {
 protected:
  void SetUp() override {
    // The scripted results are not HDF5; stand-in readers answer every series and snapshot.
    ResultViewReaders view_readers{
        [](const std::filesystem::path&) { return nlohmann::json::object(); },
        [](const std::filesystem::path&, std::optional<std::size_t>) {
          return nlohmann::json::object();
        }};
    daemon_ = std::make_unique<Daemon>(loopback_config(folder_.path() / "data", 1), runner_,
                                       [](const std::filesystem::path&, const std::string& name) {
                                         return nlohmann::json{{"name", name}};
                                       },
                                       view_readers);
    client_ = std::make_unique<httplib::Client>("127.0.0.1", daemon_->port());
    document_ = nlohmann::json::parse(openapi_document());
  }
  TemporaryFolder folder_;
  ScriptedCaseRunner runner_;
  std::unique_ptr<Daemon> daemon_;
  std::unique_ptr<httplib::Client> client_;
  nlohmann::json document_;
};

TEST_F(OpenApi, ServedDocumentIsOpenApi3AndTheCompiledInFile) {
  const auto served = get_json(*client_, "/v1/openapi.json");
  EXPECT_EQ(served.status, 200);
  EXPECT_EQ(served.body, document_);
  EXPECT_TRUE(document_.at("openapi").get<std::string>().starts_with("3."));
}

TEST_F(OpenApi, EveryRouteIsDocumentedAndEveryDocumentedOperationIsARoute) {
  std::set<std::pair<std::string, std::string>> registered;
  for (const auto& route : daemon_->api().routes()) registered.insert({route.method, route.path});
  const auto documented = documented_operations(document_);
  for (const auto& route : registered) {
    EXPECT_EQ(documented.count(route), 1u) << route.first << " " << route.second << " undocumented";
  }
  for (const auto& operation : documented) {
    EXPECT_EQ(registered.count(operation), 1u)
        << operation.first << " " << operation.second << " documented but not served";
  }
  EXPECT_EQ(registered.size(), 15u);
}

TEST_F(OpenApi, EveryDocumentedOperationAnswersWithADocumentedStatus) {
  const auto done = submit_ok(*client_, scripted_case(1, 1));
  ASSERT_TRUE(wait_until([&] { return job_state(*client_, done) == "succeeded"; }));
  for (const auto& [method, path] : documented_operations(document_)) {
    auto url = path;
    if (const auto at = url.find("{id}"); at != std::string::npos) {
      url.replace(at, 4, std::to_string(done));
    }
    if (path.ends_with("/series")) url += "?name=ru";
    const auto result = method == "GET"
                            ? client_->Get(url.c_str())
                            : client_->Post(url.c_str(), scripted_case(1, 1).dump(),
                                            "application/json");
    ASSERT_TRUE(result) << method << " " << url;
    const auto& responses = document_.at("paths").at(path).at(with_case(method, ::tolower)).at("responses");
    EXPECT_TRUE(responses.contains(std::to_string(result->status)))
        << method << " " << url << " answered " << result->status << ": " << result->body;
    EXPECT_EQ(result->body.find("no route"), std::string::npos) << method << " " << url;
  }
}

// The Job schema both ways: every key a job's JSON has is a documented property, and every
// documented property is in it, for a job submitted alone and for a sweep's child.
TEST_F(OpenApi, JobJsonHasExactlyTheDocumentedProperties) {
  std::set<std::string> documented;
  for (const auto& [key, value] : document_.at("components").at("schemas").at("Job").at("properties").items()) {
    documented.insert(key);
  }
  const auto alone = submit_ok(*client_, scripted_case(1, 1));
  const nlohmann::json sweep{{"base", scripted_case(1, 1)},
                             {"axes", {{{"pointer", "/test/steps"}, {"values", {1, 2}}}}}};
  const auto created = post_json(*client_, "/v1/sweeps", sweep);
  ASSERT_EQ(created.status, 201) << created.body.dump();
  const std::int64_t child = created.body.at("jobs").at("children").at(1);
  for (const auto id : {alone, child}) {
    const auto job = get_json(*client_, "/v1/jobs/" + std::to_string(id)).body;
    std::set<std::string> served;
    for (const auto& [key, value] : job.items()) served.insert(key);
    EXPECT_EQ(served, documented) << job.dump();
  }
  EXPECT_TRUE(get_json(*client_, "/v1/jobs/" + std::to_string(alone)).body.at("sweep_id").is_null());
  EXPECT_EQ(get_json(*client_, "/v1/jobs/" + std::to_string(child)).body.at("sweep_id"),
            created.body.at("id"));
}

}  // namespace
}  // namespace liqdem::service
