#pragma once
// Frame specs as users of render farms write them: "1-100", "1-100x5", "1,5,9", "1-10,20-30x2".
// A part is a frame N, a range A-B (inclusive) or a range with a step A-BxS; numbers may be
// negative ("-3--1"). The frames come out in the order written; a frame named twice is refused,
// since two tasks would write the same output file.
#include <string>
#include <vector>

namespace tessera::node {

// Throws std::invalid_argument naming the part that cannot be read and what was expected.
std::vector<int> parseFrameSpec(const std::string& spec, size_t maxFrames = 100000);

// The shortest spec of the same frames in the same order ("1-9x2,20"), for display.
std::string formatFrameSpec(const std::vector<int>& frames);

}  // namespace tessera::node
