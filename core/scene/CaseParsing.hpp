#pragma once
// The case parser's parts: the scene (CaseScene.cpp) and the stages (CaseStages.cpp). Used only
// by parse_case.
#include <optional>
#include <string>
#include <vector>

#include "core/scene/CaseDescription.hpp"
#include "core/scene/CaseJsonReader.hpp"

namespace liqdem::case_parsing {

using case_json::CaseErrors;
using case_json::json;

// What later checks may rely on: a fact is false when its part of the scene was invalid, so a
// single mistake does not cascade into errors about everything that depends on it.
struct SceneFacts {
  bool domain_valid = false;
  bool water_declared = false;  // /scene/water is present, valid or not
  bool walls_valid = false;
};

// parse_case's work: the typed case, with every error and the keys used left in `errors`.
CaseDescription parse_case_into(const json& case_json, const CaseLimits& limits,
                                CaseErrors& errors);

SceneSpec parse_scene(const json& scene, const std::string& path, bool starts_from_result,
                      const CaseLimits& limits, CaseErrors& errors, SceneFacts& facts);

std::vector<StageSpec> parse_stages(const json& stages, const std::string& path,
                                    const SceneSpec& scene, const SceneFacts& facts,
                                    bool starts_from_result, CaseErrors& errors);

// A list of cells, each inside the grid. `grid` is nullopt when the domain has no cells; then
// the list is refused unless the domain was invalid anyway (domain_valid false).
std::vector<CellIndex> parse_cells(const json& cells, const std::string& path,
                                   const std::optional<CellGridSpec>& grid, bool domain_valid,
                                   CaseErrors& errors);

// A water source in a cell; end_time defaults to default_end.
std::optional<CellSource> parse_cell_source(const json& source, const std::string& path,
                                            const std::optional<CellGridSpec>& grid,
                                            bool domain_valid, double default_end,
                                            CaseErrors& errors);

// A water block's "coupling_interval": "auto" (0) or DEM steps per water update, 1 to 1000.
std::optional<int> parse_coupling_interval(case_json::ObjectReader& water);

// Drained face names: known, each once, not a periodic x face.
std::vector<DomainFace> parse_faces(const json& faces, const std::string& path, bool periodic_x,
                                    CaseErrors& errors);

}  // namespace liqdem::case_parsing
