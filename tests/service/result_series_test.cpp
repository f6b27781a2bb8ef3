// The quick-look series JSON read from a real result file written by the core's ResultWriter.
#include <gtest/gtest.h>

#include "core/output/ResultWriter.hpp"
#include "server/ResultSeriesJson.hpp"
#include "tests/service/ServiceTestSupport.hpp"

namespace liqdem::service {
namespace {

class ResultSeries : public ::testing::Test {
 protected:
  void SetUp() override {
    ResultOptions options;
    options.write_xdmf = false;
    ResultWriter writer(file_, options);
    writer.declare_series("plate", {{"shear_stress", "Pa"}, {"shear_strain", "1"}});
    const double first[] = {10.0, 0.001};
    const double second[] = {20.0, 0.002};
    writer.append_series("plate", 0.0, first);
    writer.append_series("plate", 0.5, second);
    writer.declare_cell_series("excess_pore_pressure", {{1, 1, 0}, {1, 1, 1}}, "Pa");
    const double cells_at_0[] = {1.0, 2.0};
    const double cells_at_1[] = {3.0, 4.0};
    writer.append_cell_series("excess_pore_pressure", 0.0, cells_at_0);
    writer.append_cell_series("excess_pore_pressure", 1.0, cells_at_1);
    writer.close();
  }
  testing::TemporaryFolder folder_;
  std::filesystem::path file_ = folder_.path() / "result.h5";
};

TEST_F(ResultSeries, SeriesComeWithTimeAndEveryColumnAndItsUnits) {
  const auto series = read_result_series(file_, "plate");
  EXPECT_EQ(series.at("kind"), "series");
  EXPECT_EQ(series.at("time"), nlohmann::json({0.0, 0.5}));
  ASSERT_EQ(series.at("columns").size(), 2u);
  EXPECT_EQ(series.at("columns").at(0).at("name"), "shear_stress");
  EXPECT_EQ(series.at("columns").at(0).at("units"), "Pa");
  EXPECT_EQ(series.at("columns").at(0).at("values"), nlohmann::json({10.0, 20.0}));
  EXPECT_EQ(series.at("columns").at(1).at("values"), nlohmann::json({0.001, 0.002}));
}

TEST_F(ResultSeries, CellSeriesComeAsOneRowPerTime) {
  const auto cells = read_result_series(file_, "excess_pore_pressure");
  EXPECT_EQ(cells.at("kind"), "cells");
  EXPECT_EQ(cells.at("cells"), nlohmann::json({{1, 1, 0}, {1, 1, 1}}));
  EXPECT_EQ(cells.at("units"), "Pa");
  EXPECT_EQ(cells.at("values"), nlohmann::json({{1.0, 2.0}, {3.0, 4.0}}));
}

TEST_F(ResultSeries, UnknownNameListsWhatTheFileHolds) {
  try {
    read_result_series(file_, "ru");
    FAIL();
  } catch (const std::invalid_argument& error) {
    EXPECT_EQ(std::string(error.what()),
              "no series \"ru\" in this result; series: plate; cell series: excess_pore_pressure");
  }
}

}  // namespace
}  // namespace liqdem::service
