#pragma once
// The core function `liqdem plot RESULT` calls: the paper's figures (Fig. 3, 5, 7 ...) drawn
// from one result file. Declared here for the CLI; the implementation belongs to the core's
// output code (core/output/ResultPlot.cpp, which cli/CMakeLists.txt looks for), and this
// declaration moves there with it.
#include <filesystem>
#include <vector>

namespace liqdem {

// Writes every plot the result file supports into output_dir (created if needed); returns the
// files written. Throws std::runtime_error naming the file and what is missing from it.
std::vector<std::filesystem::path> plot_result(const std::filesystem::path& result_file,
                                               const std::filesystem::path& output_dir);

}  // namespace liqdem
