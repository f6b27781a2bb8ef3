// schema/case.schema.json and the parser describe one format: the schema's object definitions
// list exactly the keys the parser accepts, its enumerations exactly the parser's names, and
// every accepted key is exercised by a shipped case (so none is accepted but never read).
#include <gtest/gtest.h>

#include <cstdlib>
#include <set>

#include "core/scene/CaseDescription.hpp"
#include "core/scene/CaseParsing.hpp"
#include "tests/scene/CaseTestFiles.hpp"

namespace liqdem {
namespace {

using nlohmann::json;

json schema() { return test::read_json(test::source_dir() / "schema/case.schema.json"); }

std::set<std::string> as_set(const std::vector<std::string_view>& v) {
  return {v.begin(), v.end()};
}

// Every place in the schema that defines object keys or enumerated names, outside "if"
// conditions (which only test a value): each must be a top-level $defs entry so the comparison
// below sees it.
void collect_definitions(const json& node, const std::string& where, bool in_condition,
                         std::vector<std::string>& out) {
  if (node.is_object()) {
    if (!in_condition && (node.contains("properties") || node.contains("enum")))
      out.push_back(where);
    for (const auto& [k, v] : node.items())
      collect_definitions(v, where + "/" + k, in_condition || k == "if", out);
  } else if (node.is_array()) {
    for (std::size_t i = 0; i < node.size(); ++i)
      collect_definitions(node[i], where + "/" + std::to_string(i), in_condition, out);
  }
}

TEST(CaseSchema, DefinitionsLiveOnlyInDefs) {
  std::vector<std::string> places;
  collect_definitions(schema(), "", false, places);
  ASSERT_FALSE(places.empty());
  for (const std::string& p : places) {
    const bool top_level_def = p.rfind("/$defs/", 0) == 0 &&
                               p.find('/', std::string("/$defs/").size()) == std::string::npos;
    EXPECT_TRUE(top_level_def) << p << " defines keys or names outside $defs";
  }
}

TEST(CaseSchema, ObjectKeysMatchTheParser) {
  const json defs = schema().at("$defs");
  EXPECT_EQ(schema().at("$ref"), "#/$defs/case");
  std::set<std::string> schema_objects;
  for (const auto& [name, def] : defs.items()) {
    if (!def.contains("properties")) continue;
    schema_objects.insert(name);
    EXPECT_EQ(def.value("additionalProperties", true), false) << name << " allows unknown keys";
    std::set<std::string> keys;
    for (const auto& [key, unused] : def.at("properties").items()) keys.insert(key);
    bool found = false;
    for (const CaseObjectKind& kind : case_object_kinds()) {
      if (kind.name != name) continue;
      found = true;
      EXPECT_EQ(keys, as_set(kind.keys)) << "keys of " << name;
    }
    EXPECT_TRUE(found) << "schema object " << name << " is not a parser object kind";
  }
  for (const CaseObjectKind& kind : case_object_kinds())
    EXPECT_TRUE(schema_objects.count(std::string(kind.name))) << "no schema $defs/" << kind.name;
}

TEST(CaseSchema, EnumerationsMatchTheParser) {
  const json defs = schema().at("$defs");
  std::size_t schema_enums = 0;
  for (const auto& [name, def] : defs.items()) {
    if (!def.contains("enum")) continue;
    ++schema_enums;
    const std::vector<std::string> values = def.at("enum");
    bool found = false;
    for (const CaseEnumeration& e : case_enumerations()) {
      if (e.name != name) continue;
      found = true;
      EXPECT_EQ(std::set<std::string>(values.begin(), values.end()), as_set(e.values)) << name;
    }
    EXPECT_TRUE(found) << "schema enum " << name << " is not a parser enumeration";
  }
  EXPECT_EQ(schema_enums, case_enumerations().size());
}

TEST(CaseSchema, StageDefinitionsAreTheStageTypes) {
  const json defs = schema().at("$defs");
  for (const CaseEnumeration& e : case_enumerations()) {
    if (e.name != "stage_type") continue;
    for (std::string_view type : e.values) {
      const std::string def = "stage_" + std::string(type);
      ASSERT_TRUE(defs.contains(def)) << def;
      EXPECT_EQ(defs[def]["properties"]["type"]["const"], std::string(type));
    }
  }
}

TEST(CaseSchema, EveryAcceptedKeyIsUsedByAShippedCase) {
  std::set<std::string> used;
  for (const auto& f : test::all_case_files()) {
    case_json::CaseErrors errors;
    case_parsing::parse_case_into(test::read_json(f), CaseLimits{}, errors);
    EXPECT_EQ(errors.size(), 0u) << f;
    used.insert(errors.keys_read().begin(), errors.keys_read().end());
  }
  for (const CaseObjectKind& kind : case_object_kinds())
    for (std::string_view key : kind.keys)
      EXPECT_TRUE(used.count(std::string(kind.name) + "/" + std::string(key)))
          << kind.name << "/" << key << " appears in no example or test case";
}

// The shipped cases are valid for the schema too (the parser is stricter, never looser). Needs
// Python's jsonschema (Debian python3-jsonschema); skipped, and says so, when it is missing.
TEST(CaseSchema, ShippedCasesValidateAgainstTheSchema) {
  if (std::system("python3 -c 'import jsonschema' >/dev/null 2>&1") != 0)
    GTEST_SKIP() << "python3-jsonschema not installed";
  const std::string script = test::source_dir().string() + "/tests/scene/validate_with_schema.py";
  std::string cmd =
      "python3 '" + script + "' '" + test::source_dir().string() + "/schema/case.schema.json'";
  for (const auto& f : test::all_case_files()) cmd += " '" + f.string() + "'";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
}

}  // namespace
}  // namespace liqdem
