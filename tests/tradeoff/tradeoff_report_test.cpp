// The CSV, summary and gnuplot script of a hand-made result.
#include "node/tradeoff/tradeoff_report.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "node/tradeoff/pareto_front.h"

namespace tessera::node {
namespace {

TradeoffResult handMadeResult() {
  TradeoffResult r;
  r.scenePath = "scene.txtpb";
  r.referenceDescription = "ref.exr (given)";
  r.knobNames = {"integrator", "spp"};
  auto row = [](std::string integrator, std::string spp, double wall, double relMse) {
    TradeoffRow t;
    t.values = {std::move(integrator), std::move(spp)};
    t.wallSeconds = wall;
    t.cpuSeconds = 2 * wall;
    t.cameraRays = 100;
    t.shadowRays = 20;
    t.bounceRays = 3;
    t.error.relMse = relMse;
    t.error.rmse = std::sqrt(relMse);
    t.error.maxAbs = 1;
    return t;
  };
  r.rows = {row("path", "1", 1, 0.5), row("path", "4", 4, 0.1), row("hybrid", "1", 2, 0.02),
            row("hybrid", "4", 8, 0.03)};
  std::vector<CostError> points;
  for (const auto& t : r.rows) points.push_back({t.wallSeconds, t.error.relMse});
  r.front = paretoFront(points);
  return r;
}

TEST(TradeoffReport, CsvRowsCarryKnobsMeasuresAndFrontFlags) {
  auto path = std::filesystem::temp_directory_path() / "tessera_tradeoff_report.csv";
  writeTradeoffCsv(path, handMadeResult());
  std::ifstream in(path);
  std::string text((std::istreambuf_iterator<char>(in)), {});
  std::filesystem::remove(path);
  EXPECT_EQ(text,
            "point,integrator,spp,wall_seconds,cpu_seconds,rays,camera_rays,shadow_rays,"
            "bounce_rays,relmse,rmse,max_abs,pareto\n"
            "0,path,1,1.000000,2.000000,123,100,20,3,0.5,0.70710678,1,1\n"
            "1,path,4,4.000000,8.000000,123,100,20,3,0.1,0.31622777,1,0\n"
            "2,hybrid,1,2.000000,4.000000,123,100,20,3,0.02,0.14142136,1,1\n"
            "3,hybrid,4,8.000000,16.000000,123,100,20,3,0.03,0.17320508,1,0\n");
}

TEST(TradeoffReport, SummaryNamesTheFastestPointPerTargetAndTheFront) {
  std::string s = tradeoffSummary(handMadeResult(), {0.2, 0.025, 0.001});
  EXPECT_NE(s.find("relMSE <= 0.2: integrator=hybrid spp=1 in 2.000 s"), std::string::npos) << s;
  EXPECT_NE(s.find("relMSE <= 0.025: integrator=hybrid spp=1"), std::string::npos) << s;
  EXPECT_NE(s.find("relMSE <= 0.001: not reached"), std::string::npos) << s;
  auto front = s.find("Pareto front");
  ASSERT_NE(front, std::string::npos);
  auto first = s.find("integrator=path spp=1:", front),
       second = s.find("integrator=hybrid spp=1:", front);
  EXPECT_NE(first, std::string::npos);
  EXPECT_LT(first, second);  // fastest first
  EXPECT_EQ(s.find("integrator=path spp=4:", front), std::string::npos);
}

TEST(TradeoffReport, GnuplotScriptHasLogAxesAllPointsAndTheFront) {
  std::string gp = tradeoffGnuplotScript(handMadeResult(), "out.png");
  EXPECT_NE(gp.find("set output 'out.png'"), std::string::npos);
  EXPECT_NE(gp.find("set logscale xy"), std::string::npos);
  EXPECT_NE(gp.find("\n4 0.1 1\n"), std::string::npos) << gp;  // time, error, CSV point number
  EXPECT_NE(gp.find("\"  1: integrator=path spp=4\""), std::string::npos) << gp;
  EXPECT_NE(gp.find("\"* 2: integrator=hybrid spp=1\""), std::string::npos) << gp;  // on the front
  auto front = gp.find("$front << EOD\n");
  ASSERT_NE(front, std::string::npos);
  EXPECT_EQ(gp.substr(front + 14, 14), "1 0.5\n2 0.02\nE");
}

}  // namespace
}  // namespace tessera::node
