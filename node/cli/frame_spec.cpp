#include "node/cli/frame_spec.h"

#include <fmt/format.h>

#include <charconv>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <unordered_map>

namespace tessera::node {
namespace {

std::string trim(const std::string& text) {
  const size_t first = text.find_first_not_of(" \t");
  if (first == std::string::npos) return {};
  return text.substr(first, text.find_last_not_of(" \t") - first + 1);
}

[[noreturn]] void refuse(const std::string& part, const std::string& why) {
  throw std::invalid_argument(fmt::format("frame spec part '{}': {}", part, why));
}

// Reads an optionally negative integer at `pos`; advances `pos` past it.
int64_t readNumber(const std::string& part, size_t& pos, const char* what) {
  int64_t value = 0;
  const char* begin = part.data() + pos;
  const char* end = part.data() + part.size();
  const auto [stop, error] = std::from_chars(begin, end, value);
  if (error == std::errc::result_out_of_range ||
      (error == std::errc() &&
       (value < std::numeric_limits<int>::min() || value > std::numeric_limits<int>::max())))
    refuse(part, fmt::format("the {} is out of range", what));
  if (error != std::errc() || stop == begin)
    refuse(part, fmt::format("expected the {} (N, A-B or A-BxS)", what));
  pos = static_cast<size_t>(stop - part.data());
  return value;
}

struct Range {
  int64_t first, last, step;
};

Range parsePart(const std::string& part) {
  size_t pos = 0;
  Range range{readNumber(part, pos, "first frame"), 0, 1};
  range.last = range.first;
  if (pos < part.size() && part[pos] == '-') {
    ++pos;
    range.last = readNumber(part, pos, "last frame");
    if (pos < part.size() && (part[pos] == 'x' || part[pos] == 'X')) {
      ++pos;
      range.step = readNumber(part, pos, "step");
      if (range.step < 1) refuse(part, "the step must be at least 1");
    }
    if (range.last < range.first)
      refuse(part,
             fmt::format("the last frame {} is before the first {}", range.last, range.first));
  }
  if (pos != part.size())
    refuse(part, fmt::format("unexpected '{}' (expected N, A-B or A-BxS)", part.substr(pos)));
  return range;
}

}  // namespace

std::vector<int> parseFrameSpec(const std::string& spec, size_t maxFrames) {
  if (trim(spec).empty())
    throw std::invalid_argument("frame spec is empty (expected e.g. 1-100, 1-100x5 or 1,5,9)");
  std::vector<int> frames;
  std::unordered_map<int, std::string> partOf;  // frame -> the part that named it
  size_t start = 0;
  while (start <= spec.size()) {
    size_t comma = spec.find(',', start);
    if (comma == std::string::npos) comma = spec.size();
    const std::string part = trim(spec.substr(start, comma - start));
    if (part.empty())
      throw std::invalid_argument(
          fmt::format("frame spec '{}' has an empty part at character {}", spec, start + 1));
    const Range range = parsePart(part);
    const uint64_t count = static_cast<uint64_t>((range.last - range.first) / range.step) + 1;
    if (frames.size() + count > maxFrames)
      refuse(part, fmt::format("the spec names more than {} frames", maxFrames));
    for (int64_t frame = range.first; frame <= range.last; frame += range.step) {
      const auto [it, inserted] = partOf.emplace(static_cast<int>(frame), part);
      if (!inserted)
        refuse(part, fmt::format("frame {} is already named by '{}'", frame, it->second));
      frames.push_back(static_cast<int>(frame));
    }
    start = comma + 1;
  }
  return frames;
}

std::string formatFrameSpec(const std::vector<int>& frames) {
  std::string text;
  size_t i = 0;
  while (i < frames.size()) {
    // The longest run of equal positive steps from frames[i]; two frames are not worth a range.
    size_t j = i + 1;
    const int64_t step = j < frames.size() ? int64_t{frames[j]} - frames[i] : 0;
    if (step > 0)
      while (j + 1 < frames.size() && int64_t{frames[j + 1]} - frames[j] == step) ++j;
    if (!text.empty()) text += ',';
    if (step > 0 && j - i >= 2) {
      text += fmt::format("{}-{}", frames[i], frames[j]);
      if (step > 1) text += fmt::format("x{}", step);
      i = j + 1;
    } else {
      text += std::to_string(frames[i]);
      ++i;
    }
  }
  return text;
}

}  // namespace tessera::node
