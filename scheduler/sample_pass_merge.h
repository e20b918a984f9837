#pragma once
// Merges a tile's sample passes into the tile the frame gets. The passes come in a fixed order
// (by first sample index) and are weighted by their sample counts, so the result depends only
// on the passes' contents, never on which worker rendered which or when they arrived.
//
// Per channel, with n_p the samples of pass p and N their sum:
//  - colour, alpha, albedo and anything else: sum n_p x_p / N, the mean of all N samples (the
//    value a single render of N samples gives, up to the float rounding of each pass);
//  - N.X/N.Y/N.Z: the same weighted mean, then normalised again;
//  - Z: the nearest non-zero depth of any pass (0: no pass hit anything);
//  - samples.Y: the sum of the passes' counts;
//  - variance.R/G/B (variance of the mean): sum n_p^2 v_p / N^2.
// Sums are taken in double and rounded to float once.
#include <cstdint>
#include <vector>

#include "renderer/util/image_buffer.h"

namespace tessera::scheduler {

struct TilePass {
  const ImageBuffer* image = nullptr;
  uint32_t samples = 0;
};

// Throws std::invalid_argument when `passes` is empty, a count is 0, or the passes differ in
// size or channels.
ImageBuffer mergeSamplePasses(const std::vector<TilePass>& passes);

}  // namespace tessera::scheduler
