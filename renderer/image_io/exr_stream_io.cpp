#include "renderer/image_io/exr_stream_io.h"

#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfInputFile.h>
#include <OpenEXR/ImfOutputFile.h>
#include <OpenEXR/ImfStringAttribute.h>
#include <fmt/format.h>

#include "renderer/image_io/exr_content_digest.h"
#include "renderer/image_io/exr_header_check.h"
#include "renderer/image_io/exr_layout.h"
#include "renderer/image_io/half_range.h"
#include "renderer/image_io/image_io_error.h"

namespace tessera {
namespace {

void checkDigest(const Imf::Header& header, const ExrImage& exr, std::string_view source) {
  const auto* attribute = header.findTypedAttribute<Imf::StringAttribute>(kExrDigestAttribute);
  if (!attribute) return;
  const auto expected = digestFromHex(attribute->value());
  if (!expected)
    throw ImageIoError(
        fmt::format("{}: attribute {} is not a 16-digit hex digest", source, kExrDigestAttribute));
  if (*expected != exrContentDigest(exr))
    throw ImageIoError(
        fmt::format("{}: content does not match its digest (the data was damaged)", source));
}

ExrImage readChecked(Imf::InputFile& file, std::string_view source, const ExrReadLimits& limits) {
  const Imf::Header& header = file.header();
  checkExrHeader(header, source, limits);
  if (!file.isComplete())
    throw ImageIoError(fmt::format("{}: image is incomplete (scanlines are missing)", source));

  const Imath::Box2i window = header.dataWindow();
  ExrImage exr;
  exr.origin = window.min;
  exr.displayWindow = header.displayWindow();
  exr.storedType = ExrPixelType::Half;
  for (auto it = header.channels().begin(); it != header.channels().end(); ++it)
    if (it.channel().type != Imf::HALF) exr.storedType = ExrPixelType::Float;
  exr.image = ImageBuffer(window.max.x - window.min.x + 1, window.max.y - window.min.y + 1,
                          channelOrder(header));
  file.setFrameBuffer(interleavedFrameBuffer(exr.image.channels, exr.image.pixels.data(), window));
  file.readPixels(window.min.y, window.max.y);
  checkDigest(header, exr, source);
  return exr;
}

}  // namespace

ExrWriteReport writeExrStream(Imf::OStream& out, const ImageBuffer& image, Imath::V2i origin,
                              const Imath::Box2i& displayWindow, const ExrWriteOptions& options,
                              std::string_view target, bool withDigest) {
  validateForExr(image, target);
  ExrImage exr{image, origin, displayWindow, options.pixelType};
  const ExrWriteReport report = fitValuesForExr(exr.image.pixels, options, target);
  exr.storedType = report.pixelType;
  try {
    Imf::Header header = makeExrHeader(displayWindow, exr.dataWindow(), exr.image.channels,
                                       report.pixelType, options.compression);
    if (withDigest)
      header.insert(kExrDigestAttribute, Imf::StringAttribute(digestToHex(exrContentDigest(exr))));
    Imf::OutputFile file(out, header);
    std::vector<Imath::half> halves;
    if (report.pixelType == ExrPixelType::Half) {
      halves = toHalf(exr.image.pixels);
      file.setFrameBuffer(
          interleavedFrameBuffer(exr.image.channels, Imf::HALF, halves.data(), exr.dataWindow()));
    } else {
      file.setFrameBuffer(
          interleavedFrameBuffer(exr.image.channels, exr.image.pixels.data(), exr.dataWindow()));
    }
    file.writePixels(exr.image.height);
  } catch (const std::exception& e) {
    throw ImageIoError(fmt::format("{}: cannot write EXR: {}", target, e.what()));
  }
  return report;
}

ExrImage readExrStream(Imf::IStream& in, uint64_t totalBytes, std::string_view source,
                       const ExrReadLimits& limits) {
  try {
    checkExrHeader(readExrHeader(in, totalBytes, source), source, limits);
    Imf::InputFile file(in);
    return readChecked(file, source, limits);
  } catch (const ImageIoError&) {
    throw;
  } catch (const std::exception& e) {
    throw ImageIoError(fmt::format("{}: not a readable OpenEXR image: {}", source, e.what()));
  }
}

}  // namespace tessera
