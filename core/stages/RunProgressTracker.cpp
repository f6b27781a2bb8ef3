#include "core/stages/RunProgressTracker.hpp"

#include <algorithm>

namespace liqdem {

namespace {
constexpr std::chrono::milliseconds kReportInterval{250};
}

RunProgressTracker::RunProgressTracker(const RunOptions& options, double total_time)
    : options_(options), total_time_(total_time) {}

void RunProgressTracker::begin_stage(const std::string& name, double duration) {
  stage_ = name;
  stage_duration_ = duration;
  stage_elapsed_ = 0;
}

void RunProgressTracker::end_stage() {
  done_time_ += stage_duration_;
  stage_elapsed_ = 0;
}

void RunProgressTracker::update(double stage_elapsed, long long steps, std::size_t particles) {
  stage_elapsed_ = std::min(stage_elapsed, stage_duration_);
  const auto now = std::chrono::steady_clock::now();
  if (now - last_report_ < kReportInterval) return;
  last_report_ = now;
  if (options_.cancel && options_.cancel->load()) throw RunCancelled();
  const double fraction = total_time_ > 0 ? (done_time_ + stage_elapsed_) / total_time_ : 0.0;
  report(std::clamp(fraction, 0.0, 1.0), steps, particles);
}

void RunProgressTracker::finish(long long steps, std::size_t particles) {
  report(1.0, steps, particles);
}

void RunProgressTracker::report(double fraction, long long steps, std::size_t particles) {
  if (!options_.on_progress) return;
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  if (first_steps_ < 0) first_steps_ = steps;
  RunProgress p;
  p.fraction = fraction;
  p.simulated_time = done_time_ + stage_elapsed_;
  p.stage = stage_;
  p.particle_steps_per_second = wall > 0 ? static_cast<double>(steps - first_steps_) * particles / wall : 0;
  p.eta_seconds = fraction > 0 ? wall * (1 - fraction) / fraction : 0;
  options_.on_progress(p);
}

}  // namespace liqdem
