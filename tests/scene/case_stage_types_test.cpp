// Each stage type parses into its own loading: a stage whose type the parser did not map (which
// once fell through to a hold) shows here as a stage whose loading has another type.
#include <gtest/gtest.h>

#include <set>
#include <string>

#include "core/scene/CaseDescription.hpp"
#include "core/scene/CaseVocabulary.hpp"
#include "tests/scene/CaseTestFiles.hpp"

namespace liqdem {
namespace {

TEST(CaseStageTypes, EveryStageParsesIntoTheLoadingOfItsType) {
  std::set<std::string> seen;
  for (const auto& file : test::all_case_files()) {
    const auto document = test::read_json(file);
    if (!document.contains("stages")) continue;  // a verification case runs no stages
    const CaseDescription c = parse_case(document);
    ASSERT_EQ(c.stages.size(), document.at("stages").size()) << file;
    for (std::size_t i = 0; i < c.stages.size(); ++i) {
      const std::string declared = document["stages"][i].at("type");
      EXPECT_EQ(stage_type_name(c.stages[i].type()), declared) << file << " stage " << i;
      seen.insert(declared);
    }
  }
  // The shipped cases hold every stage type, so each mapping above was exercised.
  for (const auto& [type, name] : case_vocabulary::kStageTypes)
    EXPECT_TRUE(seen.count(std::string(name))) << "no shipped case has a \"" << name << "\" stage";
}

}  // namespace
}  // namespace liqdem
