// `tessera compare TEST.exr REF.exr`: the error measures of docs/ACCURACY.md.
#include <fmt/format.h>

#include "node/cli/commands.h"
#include "renderer/image_io/exr_file.h"
#include "renderer/image_metrics.h"

namespace tessera::node {

void registerCompareCommand(CLI::App& app, int& exitCode) {
  auto test = std::make_shared<std::string>();
  auto ref = std::make_shared<std::string>();
  auto exclude = std::make_shared<double>(1e30);
  CLI::App* cmd = app.add_subcommand("compare", "Relative MSE, RMSE and max error of two EXRs");
  cmd->add_option("test", *test, "Image to measure")->required()->check(CLI::ExistingFile);
  cmd->add_option("reference", *ref, "Reference image")->required()->check(CLI::ExistingFile);
  cmd->add_option("--exclude-above", *exclude,
                  "Leave out pixels whose reference has a channel at or above this");
  cmd->callback([=, &exitCode]() {
    auto a = readExrFile(*test), b = readExrFile(*ref);
    ImageError e = compareImages(a.image, b.image, *exclude);
    fmt::print(
        "relmse {:.6g}\nrmse {:.6g}\nmax_abs {:.6g}\nmean_test {:.6g}\nmean_ref {:.6g}\n"
        "pixels {}\n",
        e.relMse, e.rmse, e.maxAbs, e.meanTest, e.meanRef, e.pixels);
    exitCode = 0;
  });
}

}  // namespace tessera::node
