// Where `tessera fetch -o DIR` and `submit --watch --fetch DIR` write: a path that cannot be a
// directory is refused before anything is asked of the master (no master listens at port 1),
// naming the file in the way, so a typo costs no render.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "tests/support/run_command.h"

namespace tessera {
namespace {
using testing::runTessera;
namespace fs = std::filesystem;

TEST(FetchCli, ADirectoryThatIsAFileIsRefusedBeforeTheMasterIsAsked) {
  const fs::path dir =
      fs::temp_directory_path() / ("tessera_fetch_cli_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path file = dir / "frames";
  std::ofstream(file) << "a file";
  const std::string scene = std::string(TESSERA_SOURCE_DIR) + "/scenes/motion-blur.txtpb";
  const std::string master = " --master 127.0.0.1:1 --token t";
  for (const auto& [args, expected] :
       {std::pair{"fetch j-1 -o " + file.string(), "--output: '" + file.string() + "'"},
        std::pair{"fetch j-1 -o " + (file / "a" / "b").string(),
                  "--output: '" + file.string() + "'"},
        std::pair{"submit " + scene + " -o f.exr --watch --fetch " + file.string(),
                  "--fetch: '" + file.string() + "'"}}) {
    auto r = runTessera(args + master);
    EXPECT_NE(r.exitCode, 0) << r.output;
    EXPECT_NE(r.output.find(expected + " is not a directory"), std::string::npos) << r.output;
    EXPECT_EQ(r.output.find("127.0.0.1:1"), std::string::npos) << r.output;  // not called
  }
  // A directory yet to be made is fine: the refusal is then the master's absence.
  auto r =
      runTessera("fetch j-1 -o " + (dir / "new" / "frames").string() + master + " --timeout 2");
  EXPECT_NE(r.exitCode, 0) << r.output;
  EXPECT_EQ(r.output.find("is not a directory"), std::string::npos) << r.output;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace tessera
