#include "renderer/image_io/exr_file.h"

#include <OpenEXR/ImfStdIO.h>
#include <fmt/format.h>

#include <cerrno>
#include <cstring>
#include <fstream>

#include "renderer/image_io/atomic_output_path.h"
#include "renderer/image_io/exr_stream_io.h"
#include "renderer/image_io/image_io_error.h"

namespace tessera {

ExrWriteReport writeExrFile(const std::filesystem::path& path, const ImageBuffer& image,
                            const ExrWriteOptions& options) {
  const std::string target = path.string();
  validateOutputDirectory(path);
  AtomicOutputPath output(path, ".tmp.exr");
  std::ofstream stream(output.temporary(), std::ios::binary | std::ios::trunc);
  if (!stream)
    throw ImageIoError(fmt::format("{}: cannot create {}: {}", target, output.temporary().string(),
                                   std::strerror(errno)));
  ExrWriteReport report;
  {
    Imf::StdOFStream exrStream(stream, output.temporary().c_str());
    const Imath::Box2i window(Imath::V2i(0, 0), Imath::V2i(image.width - 1, image.height - 1));
    report = writeExrStream(exrStream, image, Imath::V2i(0, 0), window, options, target, false);
  }
  stream.close();
  if (!stream) throw ImageIoError(fmt::format("{}: writing failed (disk full?)", target));
  output.commit();
  return report;
}

ExrImage readExrFile(const std::filesystem::path& path, const ExrReadLimits& limits) {
  const std::string source = path.string();
  std::error_code error;
  if (!std::filesystem::is_regular_file(path, error))
    throw ImageIoError(fmt::format("{}: no such file", source));
  const uint64_t size = std::filesystem::file_size(path, error);
  std::ifstream stream(path, std::ios::binary);
  if (!stream) throw ImageIoError(fmt::format("{}: cannot open: {}", source, std::strerror(errno)));
  Imf::StdIFStream exrStream(stream, path.c_str());
  return readExrStream(exrStream, size, source, limits);
}

}  // namespace tessera
