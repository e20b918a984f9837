// The one path rule of the renderer and the farm: resolve, then confine beneath the root; only
// regular files, never /proc, devices or FIFOs; links inside the root are fine.
#include "renderer/util/confined_path.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <fstream>

namespace tessera {
namespace {

namespace fs = std::filesystem;

class ConfinedPath : public ::testing::Test {
 protected:
  void SetUp() override {
    base = fs::temp_directory_path() /
           ("tessera-confined-" + std::to_string(getpid()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(base);
    root = base / "proj";
    outside = base / "outside";
    fs::create_directories(root / "scenes");
    fs::create_directories(root / "scripts");
    fs::create_directories(outside);
    std::ofstream(root / "scenes/box.obj") << "v 0 0 0\n";
    std::ofstream(outside / "secret.txt") << "secret";
  }
  void TearDown() override {
    detail::gConfinedPathWithoutOpenat2 = false;
    fs::remove_all(base);
  }

  // The message of the refusal, or "" when the file was opened.
  std::string refusal(const std::string& path) {
    try {
      openConfined(root, path, "field");
      return "";
    } catch (const ConfinedPathError& error) {
      EXPECT_EQ(error.field, "field");
      return error.what();
    }
  }

  fs::path base, root, outside;
};

TEST_F(ConfinedPath, AcceptsRelativeAndAbsolutePathsThatLandInsideTheRoot) {
  const fs::path canonicalRoot = fs::canonical(root);
  EXPECT_EQ(openConfined(root, "scenes/box.obj", "f").path, canonicalRoot / "scenes/box.obj");
  // A user's own absolute path with '..' that lands inside the root.
  const std::string own = (root / "scripts/../scenes/box.obj").string();
  const ConfinedFile file = openConfined(root, own, "f");
  EXPECT_EQ(file.path, canonicalRoot / "scenes/box.obj");
  EXPECT_EQ(file.size, 8u);
  EXPECT_EQ(readConfined(root, own, "f"), "v 0 0 0\n");
  // A link that stays inside the root is followed.
  fs::create_symlink("box.obj", root / "scenes/alias.obj");
  EXPECT_EQ(openConfined(root, "scenes/alias.obj", "f").path, canonicalRoot / "scenes/box.obj");
  // The root itself may be reached through a link.
  fs::create_directory_symlink(root, base / "link-to-proj");
  EXPECT_EQ(openConfined(base / "link-to-proj", "scenes/box.obj", "f").path,
            canonicalRoot / "scenes/box.obj");
}

TEST_F(ConfinedPath, RefusesPathsThatLeaveTheRootAsWritten) {
  EXPECT_NE(refusal("../outside/secret.txt").find("outside the root"), std::string::npos);
  EXPECT_NE(refusal((outside / "secret.txt").string()).find("outside the root"), std::string::npos);
  EXPECT_NE(refusal("scenes/../../outside/secret.txt").find("outside the root"), std::string::npos);
}

TEST_F(ConfinedPath, RefusesLinksThatLeaveTheRoot) {
  fs::create_symlink(outside / "secret.txt", root / "scenes/texture.png");
  fs::create_directory_symlink(outside, root / "scenes/maps");
  fs::create_symlink("../../outside/secret.txt", root / "scenes/relative.png");
  for (const char* path : {"scenes/texture.png", "scenes/maps/secret.txt", "scenes/relative.png"}) {
    const std::string message = refusal(path);
    EXPECT_NE(message.find("through a symbolic link"), std::string::npos) << path << message;
    EXPECT_EQ(message.find(outside.string()), std::string::npos)
        << "the link's target must not be revealed: " << message;
  }
  fs::create_symlink(root / "nothing", root / "scenes/dangling.png");
  EXPECT_NE(refusal("scenes/dangling.png").find("symbolic link to nothing"), std::string::npos);
}

TEST_F(ConfinedPath, RefusesProcDevicesFifosAndDirectories) {
  // Even with "/" as the root, /proc (the process's environment holds its tokens) and devices.
  for (const char* path :
       {"/proc/self/environ", "proc/self/environ", "/dev/null", "/sys/kernel/mm"}) {
    try {
      openConfined("/", path, "field");
      ADD_FAILURE() << path << " was opened";
    } catch (const ConfinedPathError& error) {
      EXPECT_NE(std::string(error.what()).find("/proc, /sys or /dev"), std::string::npos)
          << error.what();
    }
  }
  fs::create_symlink("/proc/self/environ", root / "scenes/environ");
  EXPECT_NE(refusal("scenes/environ").find("symbolic link"), std::string::npos);
  ASSERT_EQ(::mkfifo((root / "scenes/pipe.obj").c_str(), 0600), 0);
  // Refused at once: opening must not wait for a writer.
  EXPECT_NE(refusal("scenes/pipe.obj").find("is a FIFO, not a regular file"), std::string::npos);
  EXPECT_NE(refusal("scenes").find("is a directory, not a regular file"), std::string::npos);
  EXPECT_NE(refusal("scenes/missing.obj").find("not found"), std::string::npos);
}

TEST_F(ConfinedPath, TheFallbackWithoutOpenat2KeepsTheSameRule) {
  detail::gConfinedPathWithoutOpenat2 = true;
  EXPECT_EQ(readConfined(root, "scenes/box.obj", "f"), "v 0 0 0\n");
  fs::create_directory_symlink(outside, root / "scenes/maps");
  EXPECT_NE(refusal("scenes/maps/secret.txt").find("through a symbolic link"), std::string::npos);
  ASSERT_EQ(::mkfifo((root / "scenes/pipe.obj").c_str(), 0600), 0);
  EXPECT_NE(refusal("scenes/pipe.obj").find("FIFO"), std::string::npos);
}

TEST_F(ConfinedPath, ReadsRefuseFilesOverTheLimit) {
  try {
    readConfined(root, "scenes/box.obj", "f", 4);
    FAIL() << "an 8-byte file was read under a 4-byte limit";
  } catch (const ConfinedPathError& error) {
    EXPECT_NE(std::string(error.what()).find("limit of 4"), std::string::npos) << error.what();
  }
}

TEST_F(ConfinedPath, OutputsCreateTheirDirectoriesButNeverThroughALink) {
  const fs::path target = confinedOutputPath(root, "frames/shot/f.0001.exr", "out");
  EXPECT_EQ(target, fs::canonical(root) / "frames/shot/f.0001.exr");
  EXPECT_TRUE(fs::is_directory(root / "frames/shot"));
  fs::create_directory_symlink(outside, root / "linked");
  EXPECT_THROW(confinedOutputPath(root, "linked/f.exr", "out"), ConfinedPathError);
  EXPECT_THROW(confinedOutputPath(root, "linked/deeper/f.exr", "out"), ConfinedPathError);
  EXPECT_FALSE(fs::exists(outside / "deeper"));
  // A link as the file itself, pointing out: refused, nothing created outside.
  fs::create_symlink(outside / "new.exr", root / "frames/new.exr");
  EXPECT_THROW(confinedOutputPath(root, "frames/new.exr", "out"), ConfinedPathError);
  EXPECT_FALSE(fs::exists(outside / "new.exr"));
  // Through a regular file, or onto a FIFO.
  try {
    confinedOutputPath(root, "scenes/box.obj/f.exr", "out");
    FAIL() << "an output through a regular file was accepted";
  } catch (const ConfinedPathError& error) {
    EXPECT_NE(std::string(error.what()).find("not a directory"), std::string::npos) << error.what();
  }
  ASSERT_EQ(::mkfifo((root / "frames/pipe.exr").c_str(), 0600), 0);
  EXPECT_THROW(confinedOutputPath(root, "frames/pipe.exr", "out"), ConfinedPathError);
  EXPECT_THROW(confinedOutputPath(root, "../outside/f.exr", "out"), ConfinedPathError);
}

}  // namespace
}  // namespace tessera
