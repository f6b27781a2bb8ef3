// Malformed cases: each a JSON patch (RFC 6902) of a valid reduced case, with the one error it
// must produce (its JSON pointer and a fragment of the message). Asserting the error count
// guards against one mistake cascading into noise.
#include <algorithm>

#include <gtest/gtest.h>

#include "core/scene/CaseDescription.hpp"
#include "core/scene/CaseValidation.hpp"
#include "tests/scene/CaseTestFiles.hpp"

namespace liqdem {
namespace {

using nlohmann::json;

struct Malformed {
  const char* label;
  const char* base;   // file in tests/scene/data
  const char* patch;  // JSON patch
  const char* path;   // expected JSON pointer
  const char* fragment;
  std::size_t count = 1;  // errors the case produces in all
  std::size_t max_particles = CaseLimits{}.max_particles;
};

constexpr const char* T = "torsion_small.json";
constexpr const char* CV = "torsion_constant_volume_small.json";
constexpr const char* B = "boiling_small.json";
constexpr const char* S = "start_from_small.json";

const Malformed kMalformed[] = {
    {"unknown key in domain", T, R"([{"op":"add","path":"/scene/domain/periodic","value":true}])",
     "/scene/domain/periodic", "unknown key \"periodic\"; allowed here: \"size\""},
    {"unknown top-level key", T, R"([{"op":"add","path":"/stage","value":{}}])", "/stage",
     "unknown key \"stage\""},
    {"unknown key is escaped in the pointer", T, R"([{"op":"add","path":"/scene/a~1b","value":1}])",
     "/scene/a~1b", "unknown key \"a/b\""},
    {"misspelt stage key", T, R"([{"op":"add","path":"/stages/0/frictoin","value":0.1}])",
     "/stages/0/frictoin", "\"friction\""},
    {"negative radius", T,
     R"([{"op":"replace","path":"/scene/particles/radius/median","value":-0.001}])",
     "/scene/particles/radius/median", "expected a number > 0 m, got -0.001"},
    {"zero clip radius", T,
     R"([{"op":"replace","path":"/scene/particles/radius/clip/0","value":0}])",
     "/scene/particles/radius/clip/0", "expected a number > 0 m, got 0"},
    {"clip min above max", T,
     R"([{"op":"replace","path":"/scene/particles/radius/clip","value":[0.002,0.001]}])",
     "/scene/particles/radius/clip", "min <= max"},
    {"median outside clip", T,
     R"([{"op":"replace","path":"/scene/particles/radius/median","value":0.0016}])",
     "/scene/particles/radius/median", "outside the clip range [0.0007, 0.0015] m"},
    {"negative log_std", T,
     R"([{"op":"replace","path":"/scene/particles/radius/log_std","value":-0.1}])",
     "/scene/particles/radius/log_std", ">= 0"},
    // Found by the case fuzzer: a spread so wide that no draw fell inside the clip range kept
    // the validator redrawing forever (a submit that never answers).
    {"log_std far wider than the clip range", T,
     R"([{"op":"replace","path":"/scene/particles/radius/log_std","value":3.3e17}])",
     "/scene/particles/radius/log_std", "of the log-normal draws inside the clip range"},
    {"density as a string", T,
     R"([{"op":"replace","path":"/scene/particles/density","value":"2650"}])",
     "/scene/particles/density", "expected a number > 0 kg/m^3, got string"},
    {"density missing", T, R"([{"op":"remove","path":"/scene/particles/density"}])",
     "/scene/particles/density", "required: grain density"},
    {"fractional lattice count", T,
     R"([{"op":"replace","path":"/scene/particles/lattice/counts/2","value":12.5}])",
     "/scene/particles/lattice/counts/2", "expected an integer in [1, "},
    {"too many particles", T, "[]", "/scene/particles/lattice/counts",
     "6 x 4 x 12 = 288 particles exceeds the limit of 100 particles", 1, 100},
    {"lattice taller than the domain", T,
     R"([{"op":"replace","path":"/scene/particles/lattice/counts/2","value":13}])",
     "/scene/particles/lattice", "does not fit in the domain along z"},
    {"lattice longer than the periodic x", T,
     R"([{"op":"replace","path":"/scene/particles/lattice/counts/0","value":7}])",
     "/scene/particles/lattice", "periodic x length"},
    {"lattice elements overlap", T,
     R"([{"op":"replace","path":"/scene/particles/lattice/spacing","value":0.0031},
         {"op":"add","path":"/scene/particles/lattice/origin","value":[0.002,0.002,0.002]}])",
     "/scene/particles/lattice/spacing", "would overlap"},
    {"jitter of half a spacing", T,
     R"([{"op":"replace","path":"/scene/particles/lattice/jitter","value":0.5}])",
     "/scene/particles/lattice/jitter", "in [0, 0.5)"},
    {"negative friction", T, R"([{"op":"replace","path":"/scene/material/friction","value":-0.1}])",
     "/scene/material/friction", ">= 0, got -0.1"},
    {"damping ratio of 1", T,
     R"([{"op":"replace","path":"/scene/material/damping_ratio","value":1}])",
     "/scene/material/damping_ratio", "in [0, 1)"},
    {"restitution of 0", T,
     R"([{"op":"remove","path":"/scene/material/damping_ratio"},
         {"op":"add","path":"/scene/material/restitution","value":0}])",
     "/scene/material/restitution", "in (0, 1]"},
    // Found by the case fuzzer: above 0 but below the no-tension law's floor (about 0.135),
    // it passed the interval and the law's refusal escaped the validator.
    {"restitution below the law's floor", T,
     R"([{"op":"remove","path":"/scene/material/damping_ratio"},
         {"op":"add","path":"/scene/material/restitution","value":0.05}])",
     "/scene/material/restitution", "the no-tension spring-dashpot cannot dissipate more"},
    {"damping given twice", T, R"([{"op":"add","path":"/scene/material/restitution","value":0.5}])",
     "/scene/material", "either damping_ratio or restitution"},
    {"Poisson ratio of 0.5", T,
     R"([{"op":"replace","path":"/scene/material/poisson_ratio","value":0.5}])",
     "/scene/material/poisson_ratio", "in (-1, 0.5)"},
    {"wave and direct stiffness", T,
     R"([{"op":"add","path":"/scene/material/normal_stiffness","value":1e5}])", "/scene/material",
     "not both"},
    {"half of the direct stiffness", T,
     R"([{"op":"remove","path":"/scene/material/young_modulus"},
         {"op":"remove","path":"/scene/material/poisson_ratio"},
         {"op":"add","path":"/scene/material/normal_stiffness","value":1e5}])",
     "/scene/material/shear_stiffness", "required with direct stiffness"},
    {"cell smaller than a particle", T,
     R"([{"op":"replace","path":"/scene/domain","value":
          {"cell_size":0.0025,"cell_counts":[8,6,16],"periodic_x":true}}])",
     "/scene/domain/cell_size", "smaller than the largest particle diameter 0.003 m"},
    {"domain not a multiple of the cell", T,
     R"([{"op":"replace","path":"/scene/domain","value":
          {"size":[0.021,0.015,0.04],"cell_size":0.005,"periodic_x":true}}])",
     "/scene/domain/size/0", "not a whole number of cells of cell_size 0.005 m (4.2 cells)"},
    {"size and cell counts", T,
     R"([{"op":"add","path":"/scene/domain/size","value":[0.02,0.015,0.04]}])",
     "/scene/domain/cell_counts", "either size or cell_counts"},
    {"periodic x shorter than three cut-offs", "packing_small.json",
     R"([{"op":"replace","path":"/scene/domain/cell_counts/0","value":1},
         {"op":"replace","path":"/scene/particles/lattice/counts/0","value":1},
         {"op":"replace","path":"/stages/0/records/cells","value":[[0,1,0]]}])",
     "/scene/domain", "periodic x needs the domain at least"},
    {"x wall on a periodic domain", T, R"([{"op":"add","path":"/scene/walls/-","value":"x_lo"}])",
     "/scene/walls/3", "no wall on an x face"},
    {"wall twice", T, R"([{"op":"add","path":"/scene/walls/-","value":"base"}])", "/scene/walls/3",
     "listed twice"},
    {"wall with zero normal", T,
     R"([{"op":"add","path":"/scene/walls/-","value":{"point":[0,0,0.039],"normal":[0,0,0]}}])",
     "/scene/walls/3/normal", "non-zero"},
    {"wall cutting the lattice", T,
     R"([{"op":"add","path":"/scene/walls/-","value":{"point":[0,0,0.01],"normal":[0,0,1]}}])",
     "/scene/walls/3", "start behind or against this wall"},
    {"time step value and safety", T,
     R"([{"op":"add","path":"/scene/time_step","value":{"value":1e-6,"safety_factor":0.5}}])",
     "/scene/time_step", "not both"},
    {"safety factor above 1", T,
     R"([{"op":"add","path":"/scene/time_step","value":{"safety_factor":1.5}}])",
     "/scene/time_step/safety_factor", "in (0, 1]"},
    {"negative threads", T, R"([{"op":"replace","path":"/scene/threads","value":-1}])",
     "/scene/threads", "expected an integer in [0, 1024]"},
    {"gravity of two components", T, R"([{"op":"add","path":"/scene/gravity","value":[0,-9.81]}])",
     "/scene/gravity", "array of 3 numbers"},
    {"format version 2", T, R"([{"op":"add","path":"/format_version","value":2}])",
     "/format_version", "expected an integer in [1, 1]"},
    {"zero permeability", T, R"([{"op":"replace","path":"/scene/water/permeability","value":0}])",
     "/scene/water/permeability", "expected a number > 0 m/s"},
    {"permeability law unknown", T,
     R"([{"op":"add","path":"/scene/water/permeability_law","value":{"law":"darcy"}}])",
     "/scene/water/permeability_law/law", "expected one of \"constant\", \"kozeny_carman\", got \"darcy\""},
    {"kozeny-carman without its reference", T,
     R"([{"op":"add","path":"/scene/water/permeability_law","value":{"law":"kozeny_carman"}}])",
     "/scene/water/permeability_law/reference_porosity", "required"},
    {"reference porosity of 1", T,
     R"([{"op":"add","path":"/scene/water/permeability_law","value":{"law":"kozeny_carman","reference_porosity":1}}])",
     "/scene/water/permeability_law/reference_porosity", "in (0, 1)"},
    {"cap below the reference permeability", T,
     R"([{"op":"add","path":"/scene/water/permeability_law","value":
          {"law":"kozeny_carman","reference_porosity":0.4,"max_permeability":1e-9}},
         {"op":"remove","path":"/stages/0/water/permeability"}])",
     "/scene/water/permeability_law/max_permeability", "expected at least the water's permeability"},
    {"reference porosity above the default cap", T,
     R"([{"op":"add","path":"/scene/water/permeability_law","value":{"law":"kozeny_carman","reference_porosity":0.95}}])",
     "/scene/water/permeability_law/reference_porosity", "give max_permeability"},
    {"constant law with a reference", T,
     R"([{"op":"add","path":"/scene/water/permeability_law","value":{"law":"constant","reference_porosity":0.4}}])",
     "/scene/water/permeability_law/reference_porosity", "only a \"kozeny_carman\" law"},
    {"stage permeability above the cap", T,
     R"([{"op":"add","path":"/scene/water/permeability_law","value":
          {"law":"kozeny_carman","reference_porosity":0.4,"max_permeability":1}},
         {"op":"add","path":"/stages/0/water","value":{"permeability":2}}])",
     "/stages/0/water/permeability", "expected at most /scene/water/permeability_law/max_permeability 1 m/s"},
    {"coupling interval a word", T,
     R"([{"op":"add","path":"/scene/water/coupling_interval","value":"fast"}])",
     "/scene/water/coupling_interval", "expected \"auto\" or an integer in [1, 1000], got \"fast\""},
    {"coupling interval zero", T,
     R"([{"op":"add","path":"/stages/0/water/coupling_interval","value":0}])",
     "/stages/0/water/coupling_interval", "expected an integer in [1, 1000], got 0"},
    {"coupling interval in torsion", T,
     R"([{"op":"add","path":"/stages/1/water","value":{"coupling_interval":4}}])", "/stages/1/water",
     "a torsion_shear stage updates the water every step"},
    {"zero unit weight of water", T,
     R"([{"op":"add","path":"/scene/water/unit_weight","value":0}])", "/scene/water/unit_weight",
     "> 0 N/m^3"},
    {"negative stage bulk modulus", T,
     R"([{"op":"replace","path":"/stages/0/water/bulk_modulus","value":-1}])",
     "/stages/0/water/bulk_modulus", "> 0 Pa"},
    {"unknown water update", T, R"([{"op":"add","path":"/scene/water/update","value":"crank"}])",
     "/scene/water/update", "expected one of \"explicit\", \"implicit\", got \"crank\""},
    {"unknown drained face", T,
     R"([{"op":"replace","path":"/stages/0/water/drained_faces","value":["roof"]}])",
     "/stages/0/water/drained_faces/0", "expected one of \"x_lo\""},
    {"drained periodic face", T,
     R"([{"op":"replace","path":"/stages/0/water/drained_faces","value":["x_lo"]}])",
     "/stages/0/water/drained_faces/0", "water crosses it"},
    {"record cell outside the grid", T,
     R"([{"op":"replace","path":"/stages/0/records/cells/0","value":[1,3,0]}])",
     "/stages/0/records/cells/0", "outside the grid of 4 x 3 x 8 cells"},
    {"negative cell index", T,
     R"([{"op":"replace","path":"/stages/0/records/cells/0","value":[-1,0,0]}])",
     "/stages/0/records/cells/0/0", "expected an integer in [0, "},
    {"water record cell outside", B,
     R"([{"op":"replace","path":"/scene/water/record_cells/2","value":[2,1,8]}])",
     "/scene/water/record_cells/2", "outside the grid"},
    {"source cell outside the grid", B,
     R"([{"op":"replace","path":"/stages/1/source/cell","value":[4,1,0]}])",
     "/stages/1/source/cell", "outside the grid of 4 x 3 x 8 cells"},
    {"source with rate and pressure", B,
     R"([{"op":"add","path":"/stages/1/source/pressure","value":100}])", "/stages/1/source",
     "exactly one of inflow_rate"},
    {"source ending before it starts", B,
     R"([{"op":"add","path":"/stages/1/source/start_time","value":0.1},
         {"op":"add","path":"/stages/1/source/end_time","value":0.05}])",
     "/stages/1/source/end_time", "end_time > start_time"},
    {"empty stage list", T, R"([{"op":"replace","path":"/stages","value":[]}])", "/stages",
     "at least one stage"},
    {"unknown stage type", T, R"([{"op":"replace","path":"/stages/1/type","value":"shake"}])",
     "/stages/1/type", "expected one of \"packing\", \"torsion_shear\", \"boiling\", \"hold\""},
    {"stage without type", T, R"([{"op":"remove","path":"/stages/0/type"}])", "/stages/0/type",
     "required: the stage type"},
    {"stage that is not an object", T, R"([{"op":"replace","path":"/stages/0","value":"pack"}])",
     "/stages/0", "expected a stage object"},
    {"duplicate stage name", T, R"([{"op":"replace","path":"/stages/1/name","value":"pack"}])",
     "/stages/1/name", "used twice"},
    {"stage name with a space", T, R"([{"op":"replace","path":"/stages/0/name","value":"pack 1"}])",
     "/stages/0/name", "letters, digits"},
    {"end time missing", T, R"([{"op":"remove","path":"/stages/0/end/time"}])",
     "/stages/0/end/time", "required: the longest time the stage runs"},
    {"zero settling ratio", T,
     R"([{"op":"replace","path":"/stages/0/end/settling/kinetic_energy_ratio","value":0}])",
     "/stages/0/end/settling/kinetic_energy_ratio", "> 0"},
    {"settling in a boiling stage", B,
     R"([{"op":"add","path":"/stages/1/end/settling","value":{}}])", "/stages/1/end/settling",
     "ends only packing and hold"},
    {"settling without gravity", T, R"([{"op":"add","path":"/scene/gravity","value":[0,0,0]}])",
     "/stages/0/end/settling", "/scene/gravity is zero"},
    {"end in a torsion stage", T, R"([{"op":"add","path":"/stages/1/end","value":{"time":1}}])",
     "/stages/1/end", "unknown key \"end\""},
    {"porosity above 1", T,
     R"([{"op":"add","path":"/stages/0/expected_porosity","value":{"min":0.3,"max":1.2}}])",
     "/stages/0/expected_porosity/max", "in (0, 1)"},
    {"porosity range reversed", T,
     R"([{"op":"add","path":"/stages/0/expected_porosity","value":{"min":0.5,"max":0.4}}])",
     "/stages/0/expected_porosity/max", "expected max > min"},
    {"torsion first without a specimen", T, R"([{"op":"remove","path":"/stages/0"}])",
     "/stages/0/type", "needs a packed specimen"},
    {"boiling first without a specimen", B, R"([{"op":"remove","path":"/stages/0"}])",
     "/stages/0/type", "needs a packed specimen"},
    {"torsion without periodic x", T,
     R"([{"op":"replace","path":"/scene/domain/periodic_x","value":false}])",
     "/scene/domain/periodic_x", "needs periodic_x: true"},
    {"torsion without the base wall", T,
     R"([{"op":"replace","path":"/scene/walls","value":["y_lo","y_hi"]}])", "/scene/walls",
     "needs the wall \"base\""},
    {"vertical stress missing", T, R"([{"op":"remove","path":"/stages/1/vertical_stress"}])",
     "/stages/1/vertical_stress", "required: vertical stress"},
    {"negative confining pressure", T,
     R"([{"op":"replace","path":"/stages/1/confining_pressure","value":-5}])",
     "/stages/1/confining_pressure", ">= 0 Pa"},
    {"plate level of 1", T, R"([{"op":"add","path":"/stages/1/plate_level","value":1}])",
     "/stages/1/plate_level", "in (0, 1)"},
    {"stress ratio in strain control", T,
     R"([{"op":"add","path":"/stages/1/control/cyclic_stress_ratio","value":0.2}])",
     "/stages/1/control/cyclic_stress_ratio", "not used in strain control"},
    {"stress control without a ratio", T,
     R"([{"op":"replace","path":"/stages/1/control","value":{"mode":"stress","frequency":20,"cycles":2}}])",
     "/stages/1/control/cyclic_stress_ratio", "required: shear stress amplitude"},
    {"zero cycles", T, R"([{"op":"replace","path":"/stages/1/control/cycles","value":0}])",
     "/stages/1/control/cycles", "expected an integer in [1, 100000], got 0"},
    {"zero frequency", T, R"([{"op":"replace","path":"/stages/1/control/frequency","value":0}])",
     "/stages/1/control/frequency", "> 0 Hz"},
    {"ru threshold above 1", T,
     R"([{"op":"add","path":"/stages/1/liquefaction","value":{"pore_pressure_ratio":1.5}}])",
     "/stages/1/liquefaction/pore_pressure_ratio", "in (0, 1]"},
    {"constant volume with water", T,
     R"([{"op":"replace","path":"/stages/1/drainage","value":"constant_volume"},
         {"op":"remove","path":"/stages/1/confining_pressure"}])",
     "/stages/1/drainage", "remove /scene/water"},
    {"undrained without water", CV,
     R"([{"op":"replace","path":"/stages/1/drainage","value":"undrained"},
         {"op":"add","path":"/stages/1/confining_pressure","value":20000}])",
     "/stages/1/drainage", "undrained shear needs pore water"},
    {"undrained without confining pressure", T,
     R"([{"op":"remove","path":"/stages/1/confining_pressure"}])", "/stages/1/confining_pressure",
     "give it in Pa"},
    {"settling criterion without a consolidation time", CV,
     R"([{"op":"replace","path":"/stages/1/consolidation_time","value":0},
         {"op":"remove","path":"/stages/1/consolidation_creep_strain"},
         {"op":"add","path":"/stages/1/consolidation_strain_rate","value":0.01}])",
     "/stages/1/consolidation_strain_rate", "needs a consolidation_time > 0 s"},
    {"creep criterion without a consolidation time", CV,
     R"([{"op":"replace","path":"/stages/1/consolidation_time","value":0},
         {"op":"add","path":"/stages/1/consolidation_creep_strain","value":1e-4}])",
     "/stages/1/consolidation_creep_strain", "needs a consolidation_time > 0 s"},
    {"negative creep criterion", CV,
     R"([{"op":"add","path":"/stages/1/consolidation_creep_strain","value":-1}])",
     "/stages/1/consolidation_creep_strain", "> 0"},
    {"negative settling criterion", CV,
     R"([{"op":"add","path":"/stages/1/consolidation_strain_rate","value":-1}])",
     "/stages/1/consolidation_strain_rate", "> 0 1/s"},
    {"B check at constant volume", CV,
     R"([{"op":"add","path":"/stages/1/undrained_load_step","value":2000}])", "/stages/1/undrained_load_step",
     "needs \"undrained\" drainage and \"membrane\" sides"},
    {"B check of zero", T,
     R"([{"op":"add","path":"/stages/1/undrained_load_step","value":0}])", "/stages/1/undrained_load_step", "> 0 Pa"},
    {"membrane sides at constant volume", CV,
     R"([{"op":"add","path":"/stages/1/sides","value":"membrane"}])", "/stages/1/sides",
     "constant_volume keeps the rigid y walls"},
    {"confining pressure with wall sides", T,
     R"([{"op":"add","path":"/stages/1/sides","value":"walls"}])", "/stages/1/confining_pressure",
     "remove confining_pressure"},
    {"unknown sides", T,
     R"([{"op":"add","path":"/stages/1/sides","value":"rubber"}])", "/stages/1/sides", "membrane"},
    {"confining pressure at constant volume", CV,
     R"([{"op":"add","path":"/stages/1/confining_pressure","value":20000}])",
     "/stages/1/confining_pressure", "keeps the rigid y walls"},
    {"undrained with a drained face", T,
     R"([{"op":"replace","path":"/scene/water/drained_faces","value":["top"]}])",
     "/stages/1/drainage", "every face impermeable"},
    {"torsion series in packing", T,
     R"([{"op":"add","path":"/stages/0/records/series/-","value":"shear_stress"}])",
     "/stages/0/records/series/3", "recorded only in torsion_shear stages"},
    {"unknown series", T,
     R"([{"op":"replace","path":"/stages/0/records/series/0","value":"energy"}])",
     "/stages/0/records/series/0", "expected one of \"kinetic_energy\""},
    {"cells without cell series", T, R"([{"op":"remove","path":"/stages/0/records/cell_series"}])",
     "/stages/0/records/cells", "no cell_series"},
    {"cells in a case without a grid", CV,
     R"([{"op":"add","path":"/stages/0/records/cell_series","value":["void_ratio"]},
         {"op":"add","path":"/stages/0/records/cells","value":[[0,0,0]]}])",
     "/stages/0/records/cells", "need a cell grid"},
    {"pore pressure in a dry case", CV,
     R"([{"op":"add","path":"/stages/0/records/cell_series","value":["excess_pore_pressure"]}])",
     "/stages/0/records/cell_series/0", "needs pore water"},
    {"stage water in a dry case", CV,
     R"([{"op":"add","path":"/stages/0/water","value":{"permeability":1}}])", "/stages/0/water",
     "the scene has no water"},
    {"water without a cell grid", CV,
     R"([{"op":"remove","path":"/stages/1"},
         {"op":"add","path":"/scene/water","value":{"permeability":1e-3}}])",
     "/scene/water", "needs a cell grid"},
    {"snapshot times decreasing", B,
     R"([{"op":"replace","path":"/stages/1/records/snapshots/times","value":[0.1,0.05]}])",
     "/stages/1/records/snapshots/times/1", "must increase"},
    {"snapshot after the stage ends", B,
     R"([{"op":"replace","path":"/stages/1/records/snapshots/times","value":[0,0.5]}])",
     "/stages/1/records/snapshots/times/1", "in [0, 0.2] s"},
    {"snapshot times and interval", B,
     R"([{"op":"add","path":"/stages/1/records/snapshots/interval","value":0.05}])",
     "/stages/1/records/snapshots", "exactly one of times"},
    {"lattice with start_from", T,
     R"([{"op":"add","path":"/start_from","value":{"result":"a.h5"}}])", "/scene/particles/lattice",
     "not allowed with /start_from", 3},
    {"start_from result and job", S,
     R"([{"op":"replace","path":"/start_from","value":{"result":"a.h5","job":"7"}}])",
     "/start_from", "exactly one of result"},
    {"empty job id", S, R"([{"op":"replace","path":"/start_from","value":{"job":""}}])",
     "/start_from/job", "expected a job id"},
    {"unknown verification case", T,
     R"([{"op":"remove","path":"/scene"},{"op":"remove","path":"/stages"},
         {"op":"add","path":"/verification","value":{"case":"impakt","resolution":50}}])",
     "/verification/case", "expected one of \"impact\", \"energy_drift\", "},
    {"verification beside a scene", T,
     R"([{"op":"add","path":"/verification","value":{"case":"impact"}}])", "/scene",
     "not allowed beside verification", 2},
    {"unknown key in verification", T,
     R"([{"op":"remove","path":"/scene"},{"op":"remove","path":"/stages"},
         {"op":"add","path":"/verification","value":{"case":"impact","steps":50}}])",
     "/verification/steps", "unknown key \"steps\"; allowed here: \"case\", \"resolution\""},
};

void PrintTo(const Malformed& m, std::ostream* os) { *os << m.label; }

class MalformedCase : public ::testing::TestWithParam<Malformed> {};

TEST_P(MalformedCase, GivesItsError) {
  const Malformed& m = GetParam();
  const json base = test::read_json(test::source_dir() / "tests/scene/data" / m.base);
  ASSERT_TRUE(validate_case(base).empty()) << "the base case must be valid";
  const json bad = base.patch(json::parse(m.patch));
  CaseLimits limits;
  limits.max_particles = m.max_particles;
  const std::vector<CaseError> errors = validate_case(bad, limits);
  std::string all;
  for (const CaseError& e : errors) all += "\n  " + e.path + ": " + e.message;
  EXPECT_EQ(errors.size(), m.count) << all;
  const bool found = std::any_of(errors.begin(), errors.end(), [&](const CaseError& e) {
    return e.path == m.path && e.message.find(m.fragment) != std::string::npos;
  });
  EXPECT_TRUE(found) << "expected " << m.path << ": ..." << m.fragment << "...; got" << all;
}

std::string label(const ::testing::TestParamInfo<Malformed>& info) {
  std::string s = info.param.label;
  for (char& c : s)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return s;
}

INSTANTIATE_TEST_SUITE_P(Table, MalformedCase, ::testing::ValuesIn(kMalformed), label);

TEST(CaseErrors, TableHasAtLeastThirtyCases) { EXPECT_GE(std::size(kMalformed), 30u); }

TEST(CaseErrors, ParticleLimitIsInclusive) {
  const json c = test::read_json(test::source_dir() / "tests/scene/data" / T);
  EXPECT_TRUE(validate_case(c, CaseLimits{288}).empty());
  EXPECT_EQ(validate_case(c, CaseLimits{287}).size(), 1u);
}

TEST(CaseErrors, CellLimitIsInclusiveAndNamed) {
  const json c = test::read_json(test::source_dir() / "tests/scene/data" / T);  // 4 x 3 x 8 cells
  EXPECT_TRUE(validate_case(c, CaseLimits{288, 96}).empty());
  const auto errors = validate_case(c, CaseLimits{288, 95});
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0].path, "/scene/domain/cell_counts");
  EXPECT_NE(errors[0].message.find("96 water cells exceeds the limit of 95 cells"), std::string::npos)
      << errors[0].message;
}

// A grid far beyond any int (1e60 cells) is refused by the count, before a count is rounded.
TEST(CaseErrors, AnAstronomicalGridIsRefusedByItsCellCount) {
  json c = test::read_json(test::source_dir() / "tests/scene/data" / T);
  c["scene"]["domain"] = {{"size", {1e20, 1e20, 1e20}}, {"cell_size", 1e-0}, {"periodic_x", true}};
  const auto errors = validate_case(c);
  const bool named = std::any_of(errors.begin(), errors.end(), [](const CaseError& e) {
    return e.path == "/scene/domain/cell_size" && e.message.find("exceeds the limit") != std::string::npos;
  });
  EXPECT_TRUE(named);
}

// An invalid torsion frequency leaves the stage length unknown: the snapshot times are then
// not also reported as lying beyond it.
TEST(CaseErrors, UnknownStageLengthAddsNoTimeErrors) {
  json c = test::read_json(test::source_dir() / "tests/scene/data" / T);
  c["stages"][1]["control"]["frequency"] = -1;
  c["stages"][1]["records"]["snapshots"] = {{"times", {0.0, 5.0}}};
  const auto errors = validate_case(c);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0].path, "/stages/1/control/frequency");
}

TEST(CaseErrors, RootMustBeAnObject) {
  const auto errors = validate_case(json::array());
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0].path, "");
  EXPECT_NE(errors[0].message.find("expected an object"), std::string::npos);
}

TEST(CaseErrors, EveryErrorIsReportedAtOnce) {
  json c = test::read_json(test::source_dir() / "tests/scene/data" / T);
  c["scene"]["particles"]["density"] = -1;
  c["scene"]["material"]["friction"] = -1;
  c["scene"]["water"]["update"] = "magic";
  c["stages"][0]["end"]["time"] = 0;
  c["stages"][1]["control"]["cycles"] = 0;
  c["bogus"] = true;
  try {
    parse_case(c);
    FAIL() << "parse_case accepted a case with six errors";
  } catch (const CaseInvalid& e) {
    EXPECT_EQ(e.errors().size(), 6u) << e.what();
    for (const char* path :
         {"/scene/particles/density", "/scene/material/friction", "/scene/water/update",
          "/stages/0/end/time", "/stages/1/control/cycles", "/bogus"}) {
      EXPECT_NE(std::string(e.what()).find(std::string(path) + ": "), std::string::npos) << path;
    }
    // CaseInvalid is what run_case throws for an invalid case: a std::invalid_argument.
    const std::invalid_argument& base = e;
    EXPECT_NE(std::string(base.what()).find("invalid case (6 errors)"), std::string::npos);
  }
}

}  // namespace
}  // namespace liqdem

namespace liqdem {
namespace {

std::vector<CaseError> text_errors(std::string_view text) {
  try {
    read_case_text(text);
  } catch (const CaseInvalid& e) {
    return e.errors();
  }
  return {};
}

TEST(CaseText, RepeatedKeysAreErrorsWithTheirPointer) {
  const auto errors = text_errors(R"({"stages": [{"type": "hold"}, {"name": "a", "name": "b"}],
                                      "scene": {"x": 1, "x": 2}})");
  ASSERT_EQ(errors.size(), 2u);
  EXPECT_EQ(errors[0].path, "/stages/1/name");
  EXPECT_NE(errors[0].message.find("appears twice"), std::string::npos);
  EXPECT_EQ(errors[1].path, "/scene/x");
}

TEST(CaseText, SyntaxErrorGivesLineAndColumn) {
  const auto errors = text_errors("{\n  \"scene\": {,}\n}");
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0].path, "");
  EXPECT_NE(errors[0].message.find("not valid JSON: parse error at line 2, column 13"),
            std::string::npos)
      << errors[0].message;
}

TEST(CaseText, ValidTextParsesUnchanged) {
  const std::string text = R"({"a": [1, {"b": [2, 3]}, {"b": 4}], "c": {"b": 5}})";
  EXPECT_EQ(read_case_text(text), nlohmann::json::parse(text));
}

}  // namespace
}  // namespace liqdem
