// The web monitor's parts without a browser (tests/monitor drives the whole of it in Chromium):
// the live preview places each spooled tile where it belongs in the frame, scaled, and leaves
// missing ones black; sessions end when they expire and are bounded in number; user text is
// escaped in the pages.
#include <gtest/gtest.h>
#include <png.h>

#include <csetjmp>
#include <cstring>

#include "farm_fixture.h"
#include "node/master/live_preview.h"
#include "node/master/monitor_pages.h"
#include "node/master/monitor_sessions.h"
#include "renderer/image_io/exr_memory.h"
#include "renderer/image_io/quantize.h"

namespace tessera::node {
namespace {

// RGB8 pixels of a PNG, read with libpng (no transformation).
struct Rgb8 {
  png_uint_32 width = 0, height = 0;
  std::vector<uint8_t> pixels;
  const uint8_t* at(int x, int y) const {
    return &pixels[(static_cast<size_t>(y) * width + x) * 3];
  }
};

Rgb8 decodePng(const std::string& bytes) {
  struct Source {
    const std::string* bytes;
    size_t at = 0;
  } source{&bytes};
  Rgb8 out;
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    ADD_FAILURE() << "not a readable PNG";
    return {};
  }
  png_set_read_fn(png, &source, [](png_structp p, png_bytep to, png_size_t length) {
    auto* from = static_cast<Source*>(png_get_io_ptr(p));
    if (from->at + length > from->bytes->size()) png_error(p, "truncated");
    std::memcpy(to, from->bytes->data() + from->at, length);
    from->at += length;
  });
  png_read_png(png, info, PNG_TRANSFORM_IDENTITY, nullptr);
  out.width = png_get_image_width(png, info);
  out.height = png_get_image_height(png, info);
  EXPECT_EQ(png_get_color_type(png, info), PNG_COLOR_TYPE_RGB);
  png_bytepp rows = png_get_rows(png, info);
  out.pixels.resize(static_cast<size_t>(out.width) * out.height * 3);
  for (png_uint_32 y = 0; y < out.height; ++y)
    std::memcpy(&out.pixels[static_cast<size_t>(y) * out.width * 3], rows[y], out.width * 3);
  png_destroy_read_struct(&png, &info, nullptr);
  return out;
}

std::string solidTile(int width, int height, float r, float g, float b, int x0, int y0) {
  ImageBuffer tile(width, height, {"R", "G", "B", "A"});
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      tile.at(x, y, 0) = r;
      tile.at(x, y, 1) = g;
      tile.at(x, y, 2) = b;
      tile.at(x, y, 3) = 1;
    }
  return encodeExr(tile, {x0, y0}).bytes;
}

uint8_t level(float linear) {
  return static_cast<uint8_t>(std::lround(displayEncode(linear, DisplayMapping{}) * 255.0f));
}

scheduler::Task tileTask(scheduler::TaskId id, int x0, int y0, uint32_t sampleStart = 0,
                         uint32_t sampleEnd = 16) {
  scheduler::Task task;
  task.id = id;
  task.x0 = x0;
  task.y0 = y0;
  task.x1 = x0 + 32;
  task.y1 = y0 + 32;
  task.sampleStart = sampleStart;
  task.sampleEnd = sampleEnd;
  task.state = scheduler::TaskState::Done;
  return task;
}

TEST(WebMonitor, ALivePreviewPlacesEachSpooledTileAndLeavesTheMissingOnesBlack) {
  const auto root = testing::scratch("preview");
  scheduler::TileSpool spool(root / "spool");
  scheduler::JobRecord job;
  job.id = "j-1";
  job.width = 64;
  job.height = 48;
  spool.write(job.id, 1, solidTile(32, 32, 0.5f, 0.5f, 0.5f, 0, 0));
  spool.write(job.id, 2, solidTile(32, 32, 1.0f, 0.0f, 0.25f, 32, 16));
  std::vector<scheduler::Task> done{tileTask(1, 0, 0), tileTask(2, 32, 16),
                                    tileTask(3, 0, 32)};  // finished, but its file is gone: black

  const Rgb8 full = decodePng(livePreviewPng(spool, job, done, 480));
  ASSERT_EQ(full.width, 64u);
  ASSERT_EQ(full.height, 48u);
  for (int c = 0; c < 3; ++c) EXPECT_EQ(full.at(31, 31)[c], level(0.5f));
  EXPECT_EQ(full.at(32, 16)[0], level(1.0f));
  EXPECT_EQ(full.at(63, 47)[1], level(0.0f));
  EXPECT_EQ(full.at(63, 47)[2], level(0.25f));
  for (int c = 0; c < 3; ++c) {
    EXPECT_EQ(full.at(40, 8)[c], 0) << "no tile there yet";
    EXPECT_EQ(full.at(5, 40)[c], 0) << "no tile there yet";
  }

  // Half size: each output pixel shows the source pixel under its centre.
  const Rgb8 half = decodePng(livePreviewPng(spool, job, done, 32));
  ASSERT_EQ(half.width, 32u);
  ASSERT_EQ(half.height, 24u);
  EXPECT_EQ(half.at(15, 15)[0], level(0.5f));
  EXPECT_EQ(half.at(16, 8)[0], level(1.0f));
  EXPECT_EQ(half.at(16, 7)[0], 0);
  EXPECT_EQ(half.at(15, 16)[0], 0);
  std::filesystem::remove_all(root);
}

// An adaptive tile's passes are merged by sample count, as in the assembled frame; showing only
// its latest pass would show a noisier, differently weighted tile.
TEST(WebMonitor, ALivePreviewShowsATilesSamplePassesMerged) {
  const auto root = testing::scratch("preview-passes");
  scheduler::TileSpool spool(root / "spool");
  scheduler::JobRecord job;
  job.id = "j-1";
  job.width = 64;
  job.height = 32;
  spool.write(job.id, 1, solidTile(32, 32, 0.25f, 0.75f, 0.0f, 0, 0));  // samples 0-4
  spool.write(job.id, 2, solidTile(32, 32, 0.625f, 0.5f, 1.0f, 0, 0));  // samples 4-16
  spool.write(job.id, 3, solidTile(32, 32, 0.25f, 0.25f, 0.25f, 32, 0));
  const std::vector<scheduler::Task> done{tileTask(1, 0, 0, 0, 4), tileTask(2, 0, 0, 4, 16),
                                          tileTask(3, 32, 0)};
  const Rgb8 preview = decodePng(livePreviewPng(spool, job, done, 480));
  ASSERT_EQ(preview.width, 64u);
  // (4 x 0.25 + 12 x 0.625) / 16, (4 x 0.75 + 12 x 0.5) / 16, 12 / 16: exact in binary.
  EXPECT_EQ(preview.at(10, 10)[0], level(0.53125f));
  EXPECT_EQ(preview.at(10, 10)[1], level(0.5625f));
  EXPECT_EQ(preview.at(10, 10)[2], level(0.75f));
  EXPECT_EQ(preview.at(40, 10)[0], level(0.25f)) << "a tile of one pass is shown as it is";

  // Listed in any order, the passes merge the same way.
  const std::vector<scheduler::Task> reversed{done[2], done[1], done[0]};
  EXPECT_EQ(decodePng(livePreviewPng(spool, job, reversed, 480)).pixels, preview.pixels);
  std::filesystem::remove_all(root);
}

TEST(WebMonitor, SessionsExpireAndTheOldestGoesBeyondTheLimit) {
  MonitorSessions sessions(1000, 2);
  const auto first = sessions.create(0);
  EXPECT_EQ(first.id.size(), 32u);
  EXPECT_EQ(first.csrfToken.size(), 32u);
  EXPECT_NE(first.id, first.csrfToken);
  ASSERT_TRUE(sessions.find(first.id, 999));
  EXPECT_EQ(sessions.find(first.id, 999)->csrfToken, first.csrfToken);
  EXPECT_FALSE(sessions.find(first.id, 1000)) << "expired";
  EXPECT_FALSE(sessions.find("0123456789abcdef0123456789abcdef", 0));

  const auto a = sessions.create(10), b = sessions.create(20), c = sessions.create(30);
  EXPECT_FALSE(sessions.find(a.id, 40)) << "the oldest is dropped beyond the limit";
  EXPECT_TRUE(sessions.find(b.id, 40));
  EXPECT_TRUE(sessions.find(c.id, 40));
  sessions.end(b.id);
  EXPECT_FALSE(sessions.find(b.id, 40));
}

TEST(WebMonitor, PagesEscapeWhatUsersWrote) {
  EXPECT_EQ(monitor::escapeHtml("<a href=\"x\">&'"), "&lt;a href=&quot;x&quot;&gt;&amp;&#39;");
  v1::JobStatus job;
  job.set_job_id("j-7");
  job.set_name("<script>alert(1)</script>");
  job.set_state(v1::JOB_FAILED);
  job.set_error("bad \"thing\" <here>");
  const std::string jobs = monitor::jobsPage({job});
  EXPECT_NE(jobs.find("&lt;script&gt;alert(1)&lt;/script&gt;"), std::string::npos);
  EXPECT_EQ(jobs.find("<script"), std::string::npos);
  const std::string page = monitor::jobPage(job, {}, {}, "c0ffee");
  EXPECT_EQ(page.find("<script"), std::string::npos);
  EXPECT_NE(page.find("bad &quot;thing&quot; &lt;here&gt;"), std::string::npos);
  // A failed job offers retry, not pause; its form carries the CSRF token.
  EXPECT_NE(page.find("action=\"/jobs/j-7/retry\""), std::string::npos);
  EXPECT_EQ(page.find("/pause\""), std::string::npos);
  EXPECT_NE(page.find("name=\"csrf\" value=\"c0ffee\""), std::string::npos);
  EXPECT_EQ(page.find("method=\"get\""), std::string::npos);
}

}  // namespace
}  // namespace tessera::node
