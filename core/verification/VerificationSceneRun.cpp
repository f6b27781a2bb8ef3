#include "core/verification/VerificationSceneRun.hpp"

#include <algorithm>
#include <stdexcept>

#include "core/output/ResultWriter.hpp"
#include "core/verification/VerificationCase.hpp"

namespace liqdem::verification {

RunSummary run_verification_scene(const VerificationSceneSpec& spec, const nlohmann::json& case_json,
                                  const RunOptions& options) {
  const std::vector<VerificationCase> cases = verification_cases();
  const VerificationCase* c = find_verification_case(cases, spec.case_name);
  if (!c) throw std::logic_error("parse_case accepted the unknown verification case " + spec.case_name);
  // The analytical case runs in one call; progress is only its start and its end.
  auto report = [&](double fraction) {
    if (options.on_progress) options.on_progress({fraction, 0.0, spec.case_name, 0.0, 0.0});
  };
  if (options.cancel && options.cancel->load()) throw RunCancelled();
  report(0);
  const VerificationRun run = run_verification_once(*c, spec.resolution);

  if (options.result_file.has_parent_path()) std::filesystem::create_directories(options.result_file.parent_path());
  ResultWriter out(options.result_file);
  out.write_case(case_json.dump(2));
  std::map<std::string, AttributeValue> d;
  d["wall_time_s"] = run.wall_seconds;
  d["verification_case"] = c->name;
  d["verification_resolution"] = run.resolution;
  d["verification_resolution_name"] = c->resolution_name;
  d["analytical_tolerance"] = c->tolerance;
  const double largest = *std::max_element(run.errors.begin(), run.errors.end());
  d["analytical_error"] = largest;
  d["analytical_within_tolerance"] = static_cast<std::int64_t>(largest <= c->tolerance);
  for (std::size_t i = 0; i < run.comparisons.size(); ++i) {
    const std::string prefix = "analytical_" + std::to_string(i) + "_";
    d[prefix + "name"] = c->error_names[i];
    d[prefix + "error"] = run.errors[i];
    d[prefix + "measured"] = run.comparisons[i].measured;
    d[prefix + "closed_form"] = run.comparisons[i].closed_form;
  }
  out.write_diagnostics(d);
  out.close();
  report(1);

  RunSummary summary;
  summary.wall_seconds = run.wall_seconds;
  return summary;
}

}  // namespace liqdem::verification
