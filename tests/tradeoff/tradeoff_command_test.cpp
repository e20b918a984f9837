// `tessera tradeoff` end to end on a tiny scene: the CSV, the falling error, the plot, errors.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

// A diffuse floor and sphere under a soft area light: noise that falls with samples.
constexpr const char* kTinyScene = R"(
camera { position { x: 0 y: 1.5 z: -4 } look_at { x: 0 y: 0.5 z: 0 } fov_degrees: 45
         width: 64 height: 64 }
materials { name: "grey" diffuse { r: 0.6 g: 0.6 b: 0.6 } }
materials { name: "red" diffuse { r: 0.7 g: 0.2 b: 0.1 } }
objects { name: "floor" material: "grey"
  quad { corner { x: -3 y: 0 z: -3 } edge1 { x: 0 y: 0 z: 6 } edge2 { x: 6 y: 0 z: 0 } } }
objects { name: "ball" material: "red" sphere { center { x: 0 y: 0.6 z: 0 } radius: 0.6 } }
lights { name: "panel" zones: 4
  rect { corner { x: -0.5 y: 2.5 z: -0.5 } edge1 { x: 1 y: 0 z: 0 } edge2 { x: 0 y: 0 z: 1 }
         radiance { r: 8 g: 8 b: 8 } } }
render { integrator: INTEGRATOR_PATH samples_per_pixel: 4 max_depth: 3 }
)";

struct CommandRun {
  int status = -1;
  std::string output;
};

CommandRun runTessera(const std::string& args, const std::string& env = "") {
  std::string command = env + " " + TESSERA_BINARY + " " + args + " 2>&1";
  CommandRun run;
  FILE* pipe = popen(command.c_str(), "r");
  char buffer[4096];
  while (size_t n = fread(buffer, 1, sizeof buffer, pipe)) run.output.append(buffer, n);
  int status = pclose(pipe);
  run.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return run;
}

std::vector<std::vector<std::string>> readCsv(const fs::path& path) {
  std::ifstream in(path);
  std::vector<std::vector<std::string>> rows;
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) cells.push_back(cell);
    rows.push_back(cells);
  }
  return rows;
}

size_t column(const std::vector<std::string>& header, const std::string& name) {
  for (size_t i = 0; i < header.size(); ++i)
    if (header[i] == name) return i;
  ADD_FAILURE() << "no column " << name;
  return 0;
}

class TradeoffCommand : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / ("tessera_tradeoff_test_" + std::to_string(getpid()));
    fs::create_directories(dir_);
    std::ofstream(dir_ / "tiny.txtpb") << kTinyScene;
    // One shared run (the slow part): a 256-spp reference and a four-point spp ladder.
    run_ = runTessera(fmt("tradeoff {} -o {} --res 32x32 --reference-spp 256 --threads 2",
                          (dir_ / "tiny.txtpb").string(), (dir_ / "ladder").string()));
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }
  static std::string fmt(const char* pattern, const std::string& a, const std::string& b) {
    std::string s = pattern;
    s.replace(s.find("{}"), 2, a);
    s.replace(s.find("{}"), 2, b);
    return s;
  }
  static fs::path dir_;
  static CommandRun run_;
};
fs::path TradeoffCommand::dir_;
CommandRun TradeoffCommand::run_;

TEST_F(TradeoffCommand, CsvHasTheColumnsAndOneRowPerLadderPoint) {
  ASSERT_EQ(run_.status, 0) << run_.output;
  auto rows = readCsv(dir_ / "ladder" / "tradeoff.csv");
  ASSERT_EQ(rows.size(), 5u);  // header + spp 1, 4, 16, 64
  EXPECT_EQ(rows[0], (std::vector<std::string>{"point", "spp", "wall_seconds", "cpu_seconds",
                                               "rays", "camera_rays", "shadow_rays", "bounce_rays",
                                               "relmse", "rmse", "max_abs", "pareto"}));
  for (size_t i = 1; i < rows.size(); ++i) EXPECT_EQ(rows[i].size(), rows[0].size());
  size_t camera = column(rows[0], "camera_rays"), spp = column(rows[0], "spp");
  size_t rays = column(rows[0], "rays");
  for (size_t i = 1; i < rows.size(); ++i) {
    // No adaptive sampling: exactly spp camera rays per pixel; the total counts them all.
    EXPECT_EQ(std::stoull(rows[i][camera]), 32ull * 32 * std::stoull(rows[i][spp]));
    EXPECT_GE(std::stoull(rows[i][rays]), std::stoull(rows[i][camera]));
    EXPECT_GT(std::stod(rows[i][column(rows[0], "wall_seconds")]), 0);
  }
  EXPECT_TRUE(fs::exists(dir_ / "ladder" / "reference.exr"));
}

TEST_F(TradeoffCommand, ErrorFallsAsSamplesRise) {
  ASSERT_EQ(run_.status, 0) << run_.output;
  auto rows = readCsv(dir_ / "ladder" / "tradeoff.csv");
  ASSERT_EQ(rows.size(), 5u);
  size_t rel = column(rows[0], "relmse"), rmse = column(rows[0], "rmse");
  for (size_t i = 2; i < rows.size(); ++i) {
    EXPECT_LT(std::stod(rows[i][rel]), std::stod(rows[i - 1][rel])) << "row " << i;
    EXPECT_LT(std::stod(rows[i][rmse]), std::stod(rows[i - 1][rmse])) << "row " << i;
  }
  // Monte Carlo: 64 times the samples cut the variance by well over an order of magnitude.
  EXPECT_LT(std::stod(rows[4][rel]), std::stod(rows[1][rel]) / 10);
}

TEST_F(TradeoffCommand, SummaryNamesTheFrontAndPlotIsAPng) {
  ASSERT_EQ(run_.status, 0) << run_.output;
  std::ifstream in(dir_ / "ladder" / "summary.txt");
  std::string summary((std::istreambuf_iterator<char>(in)), {});
  EXPECT_NE(summary.find("Pareto front"), std::string::npos);
  EXPECT_NE(summary.find("spp=64"), std::string::npos);
  if (!fs::exists("/usr/bin/gnuplot")) GTEST_SKIP() << "gnuplot is not installed";
  std::ifstream png(dir_ / "ladder" / "tradeoff.png", std::ios::binary);
  char magic[8] = {};
  png.read(magic, 8);
  EXPECT_EQ(std::string(magic, 8), std::string("\x89PNG\r\n\x1a\n", 8));
}

TEST_F(TradeoffCommand, GivenReferenceAndMissingGnuplotStillWriteTheCsv) {
  ASSERT_EQ(run_.status, 0) << run_.output;
  auto out = dir_ / "given";
  CommandRun run =
      runTessera(fmt("tradeoff {} -o {} --res 32x32 --knob spp=2,8 --threads 1 --reference ",
                     (dir_ / "tiny.txtpb").string(), out.string()) +
                     (dir_ / "ladder" / "reference.exr").string(),
                 "TESSERA_GNUPLOT=/nonexistent/gnuplot");
  ASSERT_EQ(run.status, 0) << run.output;
  EXPECT_NE(run.output.find("gnuplot was not found"), std::string::npos) << run.output;
  EXPECT_EQ(readCsv(out / "tradeoff.csv").size(), 3u);
  EXPECT_FALSE(fs::exists(out / "tradeoff.png"));
  EXPECT_TRUE(fs::exists(out / "tradeoff.gp"));  // the script, to draw it elsewhere
}

TEST_F(TradeoffCommand, BadKnobIsAnErrorNamingIt) {
  std::string scene = (dir_ / "tiny.txtpb").string();
  CommandRun unknown =
      runTessera("tradeoff " + scene + " -o " + (dir_ / "bad").string() + " --knob samples=1,2");
  EXPECT_NE(unknown.status, 0);
  EXPECT_NE(unknown.output.find("samples: unknown knob"), std::string::npos) << unknown.output;
  CommandRun badValue = runTessera("tradeoff " + scene + " -o " + (dir_ / "bad").string() +
                                   " --knob hemicube-resolution=64,7");
  EXPECT_NE(badValue.status, 0);
  EXPECT_NE(badValue.output.find("hemicube-resolution: bad value '7'"), std::string::npos)
      << badValue.output;
  EXPECT_FALSE(fs::exists(dir_ / "bad" / "tradeoff.csv"));  // refused before rendering
  CommandRun mismatched = runTessera(fmt("tradeoff {} -o {} --res 16x16 --knob spp=1 --reference ",
                                         scene, (dir_ / "bad").string()) +
                                     (dir_ / "ladder" / "reference.exr").string());
  EXPECT_NE(mismatched.status, 0);
  EXPECT_NE(mismatched.output.find("image sizes differ"), std::string::npos) << mismatched.output;
}

}  // namespace
