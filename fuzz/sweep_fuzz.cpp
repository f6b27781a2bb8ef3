// Fuzzes the sweep document parser: any bytes, as JSON, through plan_sweep (the axes, their
// expansion into children, the shared preparations and every child's validation), as the
// daemon calls it (no base file names). Every input must give a plan or SweepInvalid with its
// errors, never another exception, a crash, a leak or undefined behaviour.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include <nlohmann/json.hpp>

#include "core/sweep/SweepDocument.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const auto sweep = nlohmann::json::parse(text, nullptr, false);
  if (sweep.is_discarded()) return 0;
  liqdem::SweepOptions options;
  // Small limits keep a valid child from allocating a large scene, and few children keep one
  // input from validating thousands of cases.
  options.validate_case = [](const nlohmann::json& c) { return liqdem::validate_case(c, liqdem::CaseLimits{5000, 20000}); };
  options.max_children = 16;
  try {
    const liqdem::SweepPlan plan = liqdem::plan_sweep(sweep, options);
    for (const auto& child : plan.children) liqdem::torsion_stage_index(child.case_json);
  } catch (const liqdem::SweepInvalid&) {
    // A malformed sweep is refused with its errors; that is the expected outcome.
  }
  return 0;
}
