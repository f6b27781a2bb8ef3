// Sweep documents: expansion (product, zip), shared preparations, and malformed sweeps refused
// with a JSON pointer into the sweep and the child named.
#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "core/sweep/SweepDocument.hpp"

namespace liqdem {
namespace {

using nlohmann::json;

json base_case() {
  std::ifstream in(std::string(LIQDEM_SOURCE_DIR) + "/tests/scene/data/torsion_stress_small.json");
  return json::parse(in);
}

json csr_by_seed() {
  return {{"name", "curve"},
          {"base", base_case()},
          {"axes",
           {{{"name", "csr"}, {"pointer", "/stages/1/control/cyclic_stress_ratio"}, {"values", {0.15, 0.2, 0.3}}},
            {{"pointer", "/scene/particles/seed"}, {"values", {1, 2}}}}}};
}

SweepOptions options() { return {}; }

TEST(SweepExpansion, ProductGivesEveryCombinationFirstAxisSlowest) {
  const auto plan = plan_sweep(csr_by_seed(), options());
  ASSERT_EQ(plan.children.size(), 6u);
  EXPECT_EQ(plan.axes[1].name, "seed");  // the pointer's last token
  EXPECT_EQ(plan.children[3].values, (std::vector<json>{0.2, 2}));
  EXPECT_EQ(plan.children[3].case_json["stages"][1]["control"]["cyclic_stress_ratio"], 0.2);
  EXPECT_EQ(plan.children[3].case_json["scene"]["particles"]["seed"], 2);
}

TEST(SweepExpansion, ZipPairsTheValues) {
  auto sweep = csr_by_seed();
  sweep["combine"] = "zip";
  sweep["axes"][1]["values"] = {1, 2, 3};
  const auto plan = plan_sweep(sweep, options());
  ASSERT_EQ(plan.children.size(), 3u);
  EXPECT_EQ(plan.children[2].values, (std::vector<json>{0.3, 3}));
}

TEST(SweepExpansion, ChildrenOfOneSeedShareOnePacking) {
  const auto plan = plan_sweep(csr_by_seed(), options());
  ASSERT_EQ(plan.preparations.size(), 2u);  // one specimen per seed
  for (const auto& prep : plan.preparations) {
    EXPECT_EQ(prep.case_json["stages"].size(), 1u);
    EXPECT_EQ(prep.case_json["stages"][0]["type"], "packing");
    EXPECT_EQ(prep.children.size(), 3u);
  }
  // Children 0, 2, 4 have seed 1.
  EXPECT_EQ(plan.preparations[0].children, (std::vector<std::size_t>{0, 2, 4}));
  EXPECT_EQ(plan.preparation_of[4], 0u);
  const auto& run = plan.run_cases[4];
  EXPECT_EQ(run["stages"].size(), 1u);
  EXPECT_EQ(run["stages"][0]["type"], "torsion_shear");
  EXPECT_EQ(run["stages"][0]["control"]["cyclic_stress_ratio"], 0.3);
  EXPECT_FALSE(run["scene"]["particles"].contains("lattice"));
  EXPECT_FALSE(run["scene"]["particles"].contains("seed"));
  EXPECT_TRUE(run.contains("start_from"));
}

TEST(SweepExpansion, AnAxisOnThePackingSplitsTheSpecimens) {
  auto sweep = csr_by_seed();
  sweep["axes"][1] = {{"pointer", "/stages/0/friction"}, {"values", {0.3, 0.6}}};
  EXPECT_EQ(plan_sweep(sweep, options()).preparations.size(), 2u);
  sweep["axes"].erase(1);
  const auto plan = plan_sweep(sweep, options());  // one specimen for three stress ratios
  EXPECT_EQ(plan.preparations.size(), 1u);
  EXPECT_EQ(plan.preparations[0].children.size(), 3u);
}

TEST(SweepExpansion, NoSharingWhenEveryChildHasItsOwnSpecimen) {
  auto sweep = csr_by_seed();
  sweep["axes"] = {{{"pointer", "/scene/particles/seed"}, {"values", {1, 2}}}};
  const auto plan = plan_sweep(sweep, options());
  EXPECT_TRUE(plan.preparations.empty());
  EXPECT_TRUE(plan.run_cases.empty());
}

TEST(SweepExpansion, TopLevelStartFromGoesIntoEveryChild) {
  auto base = base_case();
  base["stages"].erase(0);
  base["scene"]["particles"] = {{"density", 2650}};
  auto sweep = json{{"base", base},
                    {"start_from", {{"job", "7"}}},
                    {"axes", {{{"pointer", "/stages/0/control/cyclic_stress_ratio"}, {"values", {0.2, 0.3}}}}}};
  const auto plan = plan_sweep(sweep, options());
  EXPECT_EQ(plan.children[1].case_json["start_from"], (json{{"job", "7"}}));
  EXPECT_TRUE(plan.preparations.empty());
}

TEST(SweepExpansion, BaseFromAFileIsReadBesideTheSweep) {
  auto sweep = csr_by_seed();
  sweep["base"] = "torsion_stress_small.json";
  SweepOptions from_folder;
  from_folder.base_folder = std::string(LIQDEM_SOURCE_DIR) + "/tests/scene/data";
  EXPECT_EQ(plan_sweep(sweep, from_folder).children.size(), 6u);
  const auto inlined = inline_sweep_base(sweep, *from_folder.base_folder);
  EXPECT_TRUE(inlined["base"].is_object());
}

json schema() {
  std::ifstream in(std::string(LIQDEM_SOURCE_DIR) + "/schema/sweep.schema.json");
  return json::parse(in);
}

TEST(SweepSchema, ObjectKeysAndCombineNamesMatchTheParser) {
  const auto defs = schema().at("$defs");
  std::size_t objects = 0;
  for (const auto& [name, def] : defs.items()) {
    if (!def.contains("properties")) continue;
    ++objects;
    EXPECT_EQ(def.value("additionalProperties", true), false) << name;
    std::vector<std::string> keys;
    for (const auto& [key, unused] : def.at("properties").items()) keys.push_back(key);
    bool found = false;
    for (const auto& kind : sweep_object_kinds()) {
      if (kind.name != name) continue;
      found = true;
      auto parser = kind.keys;
      std::sort(parser.begin(), parser.end());
      EXPECT_EQ(keys, parser) << name;  // nlohmann's object iterates keys sorted
    }
    EXPECT_TRUE(found) << name;
  }
  EXPECT_EQ(objects, sweep_object_kinds().size());
  EXPECT_EQ(defs.at("combine").at("enum").get<std::vector<std::string>>(), sweep_combine_names());
}

TEST(SweepSchema, ShippedSweepsAreValidForTheSchemaAndTheParser) {
  const std::string source = LIQDEM_SOURCE_DIR;
  const std::string example = source + "/examples/resistance_curve.json";
  SweepOptions from_examples;
  from_examples.base_folder = source + "/examples";
  std::ifstream in(example);
  const auto errors = validate_sweep(json::parse(in), from_examples);
  for (const auto& e : errors) ADD_FAILURE() << e.path << ": " << e.message;
  if (std::system("python3 -c 'import jsonschema' 2>/dev/null") != 0) GTEST_SKIP() << "no python3 jsonschema";
  const std::string command = "python3 " + source + "/tests/scene/validate_with_schema.py " + source +
                              "/schema/sweep.schema.json " + example;
  EXPECT_EQ(std::system(command.c_str()), 0) << command;
}

// The campaign's documents behind docs/liquefaction.md, each valid and planned as it ran: one
// child per combination of the axes' values (the packing sweep one per seed, specimens alone
// not being split; the shears one per specimen file and stress ratio).
TEST(SweepSchema, CampaignSweepsOfTheLiquefactionDocsAreValid) {
  const std::filesystem::path folder = std::filesystem::path(LIQDEM_SOURCE_DIR) / "docs" / "liquefaction";
  std::size_t documents = 0;
  for (const auto& entry : std::filesystem::directory_iterator(folder)) {
    if (entry.path().extension() != ".json") continue;
    ++documents;
    SweepOptions options;
    options.base_folder = folder.string();
    std::ifstream in(entry.path());
    const auto sweep = json::parse(in);
    const auto errors = validate_sweep(sweep, options);
    for (const auto& e : errors) ADD_FAILURE() << entry.path().filename() << " " << e.path << ": " << e.message;
    if (!errors.empty()) continue;
    std::size_t combinations = 1;
    for (const auto& axis : sweep.at("axes")) combinations *= axis.at("values").size();
    EXPECT_EQ(plan_sweep(sweep, options).children.size(), combinations) << entry.path().filename();
  }
  EXPECT_GE(documents, 6u);
}

struct Malformed {
  std::string what;
  std::function<void(json&)> change;
  std::string path;  // where the error must point
  std::string says;  // a piece of its message
};

class MalformedSweep : public ::testing::TestWithParam<Malformed> {};

TEST_P(MalformedSweep, IsRefusedWithAPointer) {
  auto sweep = csr_by_seed();
  GetParam().change(sweep);
  const auto errors = validate_sweep(sweep, options());
  ASSERT_FALSE(errors.empty()) << GetParam().what;
  bool found = false;
  std::string all;
  for (const auto& e : errors) {
    all += e.path + ": " + e.message + "\n";
    if (e.path == GetParam().path && e.message.find(GetParam().says) != std::string::npos) found = true;
  }
  EXPECT_TRUE(found) << GetParam().what << ": expected " << GetParam().path << " saying \"" << GetParam().says
                     << "\", got\n" << all;
  EXPECT_THROW(plan_sweep(sweep, options()), SweepInvalid);
}

const std::string kCsr = "/stages/1/control/cyclic_stress_ratio";

INSTANTIATE_TEST_SUITE_P(
    Sweeps, MalformedSweep,
    ::testing::Values(
        Malformed{"not an object", [](json& s) { s = json::array(); }, "", "a sweep is a JSON object"},
        Malformed{"unknown key", [](json& s) { s["axis"] = 1; }, "/axis", "unknown key"},
        Malformed{"no base", [](json& s) { s.erase("base"); }, "/base", "required"},
        Malformed{"base a number", [](json& s) { s["base"] = 3; }, "/base", "expected a case"},
        Malformed{"base a file for the daemon", [](json& s) { s["base"] = "x.json"; }, "/base", "inline"},
        Malformed{"no axes", [](json& s) { s.erase("axes"); }, "/axes", "required"},
        Malformed{"no axis", [](json& s) { s["axes"] = json::array(); }, "/axes", "1 to 8 axes"},
        Malformed{"axis not an object", [](json& s) { s["axes"][0] = "csr"; }, "/axes/0", "expected an axis"},
        Malformed{"axis without pointer", [](json& s) { s["axes"][0].erase("pointer"); }, "/axes/0/pointer", "required"},
        Malformed{"pointer not a pointer", [](json& s) { s["axes"][0]["pointer"] = "stages/1"; }, "/axes/0/pointer",
                  "starting with"},
        Malformed{"pointer with a bad escape", [](json& s) { s["axes"][0]["pointer"] = "/stages/~2"; },
                  "/axes/0/pointer", "followed by 0 or 1"},
        Malformed{"pointer into a missing object", [](json& s) { s["axes"][0]["pointer"] = "/stages/1/contrl/cycles"; },
                  "/axes/0/pointer", "nothing at /stages/1/contrl"},
        Malformed{"pointer past the stages", [](json& s) { s["axes"][0]["pointer"] = "/stages/5/name"; },
                  "/axes/0/pointer", "no element /stages/5"},
        Malformed{"pointer through a number", [](json& s) { s["axes"][0]["pointer"] = kCsr + "/x"; },
                  "/axes/0/pointer", "has no member"},
        Malformed{"empty values", [](json& s) { s["axes"][0]["values"] = json::array(); }, "/axes/0/values",
                  "empty array"},
        Malformed{"values not an array", [](json& s) { s["axes"][0]["values"] = 0.2; }, "/axes/0/values",
                  "expected an array"},
        Malformed{"string for a number", [](json& s) { s["axes"][0]["values"][1] = "0.2"; }, "/axes/0/values/1",
                  "expected a number"},
        Malformed{"fraction for an integer", [](json& s) { s["axes"][1]["values"][1] = 2.5; }, "/axes/1/values/1",
                  "expected an integer"},
        Malformed{"repeated value", [](json& s) { s["axes"][1]["values"] = {4, 4}; }, "/axes/1/values/1",
                  "repeats value 0"},
        Malformed{"unknown axis key", [](json& s) { s["axes"][0]["unit"] = "-"; }, "/axes/0/unit", "unknown key"},
        Malformed{"bad axis name", [](json& s) { s["axes"][0]["name"] = "c s r"; }, "/axes/0/name", "expected 1-64"},
        Malformed{"two axes of one name", [](json& s) { s["axes"][1]["name"] = "csr"; }, "/axes/1/name",
                  "already named"},
        Malformed{"overlapping axes", [](json& s) { s["axes"][1] = {{"pointer", "/stages/1/control"}, {"values", {json::object()}}}; },
                  "/axes/1/pointer", "overlaps axis 0"},
        Malformed{"zip of unequal lengths", [](json& s) { s["combine"] = "zip"; }, "/axes/1/values",
                  "equal lengths"},
        Malformed{"unknown combine", [](json& s) { s["combine"] = "cross"; }, "/combine", "\"product\" or \"zip\""},
        Malformed{"bad format version", [](json& s) { s["format_version"] = 2; }, "/format_version", "expected 1"},
        Malformed{"start_from of two kinds", [](json& s) { s["start_from"] = {{"job", "1"}, {"result", "a.h5"}}; },
                  "/start_from", "expected {\"job\""},
        Malformed{"a value out of range only after substitution",
                  [](json& s) { s["axes"][0]["values"][2] = 1.5; }, "/axes/0/values/2",
                  "child 4 (csr = 1.5, seed = 1), case " + kCsr},
        Malformed{"a new key the case does not know",
                  [](json& s) { s["axes"][0]["pointer"] = "/stages/1/control/amplitude"; }, "/axes/0/values/0",
                  "child 0"},
        Malformed{"an invalid base, named once for all children",
                  [](json& s) { s["base"]["scene"]["material"]["friction"] = -1; }, "/base/scene/material/friction",
                  "the same in 5 more children"},
        Malformed{"a mode switched so the stage is invalid",
                  [](json& s) { s["axes"][1] = {{"pointer", "/stages/1/control/mode"}, {"values", {"stress", "strain"}}}; },
                  "/base/stages/1/control/amplitude", "child 1 (csr = 0.15, mode = \"strain\")"},
        Malformed{"too many children", [](json& s) {
                    json many = json::array();
                    for (int k = 0; k < 200; ++k) many.push_back(k);
                    s["axes"][1]["values"] = many;
                    s["axes"].push_back({{"pointer", "/stages/1/control/cycles"}, {"values", many}});
                  }, "/axes", "more than 10000 children"}),
    [](const ::testing::TestParamInfo<Malformed>& info) { return "case" + std::to_string(info.index); });

// Found by the sweep fuzzer (fuzz/regressions/sweep/scene-without-particles): sharing the
// packing stripped keys from a particles object the base did not have, and threw a JSON
// type_error out of plan_sweep. Such a base, and a stage type that is no string, are errors.
TEST(SweepExpansion, ABaseWithoutParticlesOrWithANonStringStageTypeIsAnErrorNotAThrow) {
  auto no_particles = csr_by_seed();
  no_particles["base"]["scene"].erase("particles");
  std::vector<CaseError> errors;
  EXPECT_NO_THROW(errors = validate_sweep(no_particles, options()));
  EXPECT_FALSE(errors.empty());
  EXPECT_THROW(plan_sweep(no_particles, options()), SweepInvalid);

  auto numeric_type = csr_by_seed();
  numeric_type["base"]["stages"][0]["type"] = 5;
  EXPECT_NO_THROW(errors = validate_sweep(numeric_type, options()));
  EXPECT_FALSE(errors.empty());
}

}  // namespace
}  // namespace liqdem
