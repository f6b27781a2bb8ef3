#include "core/run/RunProgressFile.hpp"

#include <fstream>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

namespace liqdem {

void write_progress_file(const std::filesystem::path& file, const RunProgress& progress) {
  const auto written = std::filesystem::path(file.string() + ".writing");
  {
    std::ofstream out(written, std::ios::binary | std::ios::trunc);
    out << nlohmann::json{{"fraction", progress.fraction},
                          {"simulated_time", progress.simulated_time},
                          {"stage", progress.stage},
                          {"particle_steps_per_second", progress.particle_steps_per_second},
                          {"eta_seconds", progress.eta_seconds}}
               .dump()
        << '\n';
    out.close();
    if (!out) throw std::runtime_error("cannot write the progress file " + written.string());
  }
  std::error_code error;
  std::filesystem::rename(written, file, error);
  if (error) throw std::runtime_error("cannot write the progress file " + file.string() + ": " + error.message());
}

std::optional<RunProgress> read_progress_file(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream text;
  text << in.rdbuf();
  try {
    const auto json = nlohmann::json::parse(text.str());
    RunProgress progress;
    progress.fraction = json.at("fraction").get<double>();
    progress.simulated_time = json.at("simulated_time").get<double>();
    progress.stage = json.at("stage").get<std::string>();
    progress.particle_steps_per_second = json.at("particle_steps_per_second").get<double>();
    progress.eta_seconds = json.at("eta_seconds").get<double>();
    return progress;
  } catch (const nlohmann::json::exception&) {
    return std::nullopt;
  }
}

}  // namespace liqdem
