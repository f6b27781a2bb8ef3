#include "core/scene/CaseDescription.hpp"

#include <algorithm>

#include "core/scene/CaseParsing.hpp"
#include "core/scene/VerificationCatalogue.hpp"

namespace liqdem {

using namespace case_json;

namespace {

std::string summarize(const std::vector<CaseError>& errors) {
  std::string out = "invalid case (" + std::to_string(errors.size()) +
                    (errors.size() == 1 ? " error)" : " errors)");
  for (const CaseError& e : errors)
    out += "\n  " + (e.path.empty() ? "/" : e.path) + ": " + e.message;
  return out;
}

std::optional<StartFrom> parse_start_from(const json& v, const std::string& path,
                                          CaseErrors& errors) {
  ObjectReader r(v, path, "start_from", errors);
  const auto result = r.string("result", Need::Optional, "");
  const auto job = r.string("job", Need::Optional, "");
  if (!r.is_object()) return std::nullopt;
  if (r.has("result") == r.has("job")) {
    r.error_here("give exactly one of result (path of an HDF5 result file) or job (a job id)");
    return std::nullopt;
  }
  if (result) {
    if (result->empty())
      r.error("result", "expected the path of an HDF5 result file, got \"\"");
    else
      return ResultFileStart{*result};
  }
  if (job) {
    if (job->empty())
      r.error("job", "expected a job id, got \"\"");
    else
      return JobStart{*job};
  }
  return std::nullopt;
}

std::optional<VerificationSceneSpec> parse_verification(const json& v, const std::string& path,
                                                        CaseErrors& errors) {
  ObjectReader r(v, path, "verification", errors);
  const auto name = r.string("case", Need::Required, "the name of a verification case");
  const json* resolution = r.take("resolution");
  if (!name) return std::nullopt;
  const VerificationCatalogueEntry* c = find_verification_entry(*name);
  if (!c) {
    std::vector<std::string_view> names;
    for (const auto& k : verification_catalogue()) names.push_back(k.name);
    r.error("case", "expected one of " + quoted_list(names) + ", got \"" + *name + "\"");
    return std::nullopt;
  }
  VerificationSceneSpec spec{*name, c->sweep.back()};
  if (resolution) {
    const auto value = read_number(*resolution, r.path_of("resolution"), positive(), errors);
    if (!value) return std::nullopt;
    if (std::find(c->sweep.begin(), c->sweep.end(), *value) == c->sweep.end()) {
      std::string sweep;
      for (double x : c->sweep) sweep += (sweep.empty() ? "" : ", ") + format_number(x);
      r.error("resolution", "expected one of the " + c->resolution_name + " that " + *name + " sweeps (" + sweep +
                                "), got " + format_number(*value));
      return std::nullopt;
    }
    spec.resolution = *value;
  }
  return spec;
}

}  // namespace

StageType type_of(const PackingLoading&) { return StageType::Packing; }
StageType type_of(const TorsionShearLoading&) { return StageType::TorsionShear; }
StageType type_of(const BoilingLoading&) { return StageType::Boiling; }
StageType type_of(const HoldLoading&) { return StageType::Hold; }

StageType StageSpec::type() const {
  return std::visit([](const auto& l) { return type_of(l); }, loading);
}

CaseInvalid::CaseInvalid(std::vector<CaseError> errors)
    : std::invalid_argument(summarize(errors)), errors_(std::move(errors)) {}

namespace case_parsing {
CaseDescription parse_case_into(const json& case_json, const CaseLimits& limits,
                                CaseErrors& errors) {
  CaseDescription c;
  {
    ObjectReader r(case_json, "", "case", errors);
    c.format_version =
        static_cast<int>(r.integer("format_version", 1, 1, Need::Optional, "").value_or(1));
    c.name = r.string("name", Need::Optional, "").value_or("");
    c.description = r.string("description", Need::Optional, "").value_or("");
    if (const json* verification = r.take("verification")) {
      c.verification = parse_verification(*verification, r.path_of("verification"), errors);
      for (std::string_view key : {"scene", "start_from", "stages"})
        if (r.take(key))
          r.error(key, "not allowed beside verification, which runs its own analytical scene");
      return c;
    }
    const json* start = r.take("start_from");
    if (start) c.start_from = parse_start_from(*start, r.path_of("start_from"), errors);
    case_parsing::SceneFacts facts;
    if (const json* scene = r.take("scene", Need::Required, "the scene (an object)"))
      c.scene = case_parsing::parse_scene(*scene, r.path_of("scene"), start != nullptr, limits,
                                          errors, facts);
    if (const json* stages = r.take("stages", Need::Required, "the list of stages"))
      c.stages = case_parsing::parse_stages(*stages, r.path_of("stages"), c.scene, facts,
                                            start != nullptr, errors);
  }
  return c;
}
}  // namespace case_parsing

CaseDescription parse_case(const nlohmann::json& case_json, const CaseLimits& limits) {
  CaseErrors errors;
  CaseDescription c = case_parsing::parse_case_into(case_json, limits, errors);
  if (errors.size() > 0) throw CaseInvalid(std::move(errors.list()));
  return c;
}

std::optional<WaterSpec> stage_water(const CaseDescription& c, const StageSpec& stage) {
  if (!c.scene.water) return std::nullopt;
  WaterSpec w = *c.scene.water;
  const StageWater& o = stage.water;
  if (o.unit_weight) w.unit_weight = *o.unit_weight;
  if (o.bulk_modulus) w.bulk_modulus = *o.bulk_modulus;
  if (o.permeability) w.permeability = *o.permeability;
  if (o.drained_faces) w.drained_faces = *o.drained_faces;
  if (o.coupling_interval) w.coupling_interval = *o.coupling_interval;
  return w;
}

}  // namespace liqdem
