#include "renderer/image_io/png_preview.h"

#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <span>
#include <vector>

#include "renderer/image_io/atomic_output_path.h"
#include "renderer/image_io/exr_strip_reader.h"
#include "renderer/image_io/image_io_error.h"
#include "renderer/image_io/png_row_writer.h"

namespace tessera {
namespace {

// The temporary file of an AtomicOutputPath, written through stdio and closed with its errors
// checked.
class PreviewFile {
 public:
  explicit PreviewFile(const std::filesystem::path& path)
      : target_(path.string()), output_(path, ".tmp.png") {
    file_ = std::fopen(output_.temporary().c_str(), "wb");
    if (!file_)
      throw ImageIoError(fmt::format("{}: cannot create {}: {}", target_,
                                     output_.temporary().string(), std::strerror(errno)));
  }
  ~PreviewFile() {
    if (file_) std::fclose(file_);
  }
  PreviewFile(const PreviewFile&) = delete;
  PreviewFile& operator=(const PreviewFile&) = delete;

  PngRowWriter::Sink sink() {
    return [this](std::string_view bytes) {
      return std::fwrite(bytes.data(), 1, bytes.size(), file_) == bytes.size();
    };
  }
  const std::string& target() const { return target_; }

  void commit() {
    const bool closed = std::fclose(file_) == 0;
    file_ = nullptr;
    if (!closed) throw ImageIoError(fmt::format("{}: writing failed (disk full?)", target_));
    output_.commit();
  }

 private:
  std::string target_;
  AtomicOutputPath output_;
  std::FILE* file_ = nullptr;
};

}  // namespace

std::string encodePng(const Image8& image, const DisplayMapping& mapping) {
  if (image.pixels.size() !=
      static_cast<size_t>(std::max(image.width, 0)) * std::max(image.height, 0) * image.channels)
    throw ImageIoError(fmt::format("PNG: cannot encode a {}x{} image with {} channels and {} bytes",
                                   image.width, image.height, image.channels, image.pixels.size()));
  std::string bytes;
  PngRowWriter writer(image.width, image.height, image.channels, mapping,
                      [&](std::string_view more) {
                        bytes.append(more);
                        return true;
                      });
  const size_t stride = static_cast<size_t>(image.width) * image.channels;
  for (int y = 0; y < image.height; ++y)
    writer.writeRow(std::span(image.pixels).subspan(y * stride, stride));
  writer.finish();
  return bytes;
}

void writePngPreview(const std::filesystem::path& path, const ImageBuffer& image,
                     const DisplayMapping& mapping, bool withAlpha) {
  validateOutputDirectory(path);
  PreviewFile file(path);
  try {
    const Image8 quantized = quantize(image, mapping, withAlpha);
    PngRowWriter writer(quantized.width, quantized.height, quantized.channels, mapping,
                        file.sink());
    const size_t stride = static_cast<size_t>(quantized.width) * quantized.channels;
    for (int y = 0; y < quantized.height; ++y)
      writer.writeRow(std::span(quantized.pixels).subspan(y * stride, stride));
    writer.finish();
  } catch (const ImageIoError& e) {
    throw ImageIoError(fmt::format("{}: {}", file.target(), e.what()));
  }
  file.commit();
}

PngPreviewReport writePngPreviewFromExr(const std::filesystem::path& path,
                                        const std::filesystem::path& exr,
                                        const DisplayMapping& mapping, bool withAlpha,
                                        int stripRows) {
  if (stripRows <= 0)
    throw ImageIoError(fmt::format("{}: strip of {} rows", path.string(), stripRows));
  validateOutputDirectory(path);
  ExrStripReader reader(exr);
  PreviewFile file(path);
  PngPreviewReport report;
  try {
    PreviewRows rows(reader.width(), reader.channels(), mapping, withAlpha);
    PngRowWriter writer(reader.width(), reader.height(), rows.outputChannels(), mapping,
                        file.sink());
    ImageBuffer strip;
    std::vector<uint8_t> row(static_cast<size_t>(reader.width()) * rows.outputChannels());
    const size_t inRow = static_cast<size_t>(reader.width()) * reader.channels().size();
    for (int top = 0; top < reader.height(); top += stripRows) {
      const int count = std::min(stripRows, reader.height() - top);
      reader.read(top, count, strip);
      for (int y = 0; y < count; ++y) {
        rows.next(std::span(strip.pixels).subspan(y * inRow, inRow), row);
        writer.writeRow(row);
      }
      ++report.strips;
    }
    writer.finish();
    report.stripBytes = strip.pixels.capacity() * sizeof(float);
  } catch (const ImageIoError& e) {
    throw ImageIoError(fmt::format("{}: {}", file.target(), e.what()));
  }
  file.commit();
  return report;
}

}  // namespace tessera
