#pragma once
// A shooting round split into parts that different workers compute, merged so that the result
// does not depend on the split. Each shot's contribution to a receiver is rounded to a fixed-point
// quantum (2^-64 of the round's largest shot channel) and summed in 128-bit integers, which is
// associative: any split of the shooter list, merged in any order, gives the same bits as
// computing the whole round at once (shootRound uses this too).
//
// A part needs only the round's shooters and their unshot values (RoundInput), not the whole
// state, so that is what the master ships per round; the full state stays on the master.
#include <cstdint>
#include <vector>

#include "renderer/radiosity/fixed_point.h"
#include "renderer/radiosity/form_factor_rows.h"
#include "renderer/radiosity/radiosity_state.h"
#include "renderer/radiosity/shooting_round.h"

namespace tessera::radiosity {

struct RoundInput {
  uint64_t key = 0;                  // solutionKey() of the solve
  int64_t round = 0;                 // 0-based round number
  std::vector<int> shooters;         // shooter groups (PatchMesh::shooters)
  std::vector<RgbD> unshot;          // per shooter: the unshot radiosity it shoots (area mean)
  std::vector<RgbD> unshotEmission;  // per shooter: the own-emission part of it
  // Fixed-point quantum of the round is 2^(exponent - 64); from the largest shot channel.
  int exponent() const;
};

RoundInput makeRoundInput(const PatchMesh& mesh, uint64_t key, int64_t round,
                          const RadiosityState& state, std::vector<int> shooters);

// Part `part` of a round split into `parts`: the round's shooters whose (group) id is `part`
// modulo `parts`, in the round's order. A shooter is always in the same part of a split, so a
// worker that keeps its part from round to round finds the shooters' form-factor rows cached.
std::vector<uint32_t> partShooters(const RoundInput& input, uint32_t part, uint32_t parts);

// One part of a round: per receiver and channel, fixed-point sums.
struct RoundPartial {
  uint64_t key = 0;
  int64_t round = 0;
  uint32_t part = 0, parts = 1;
  std::vector<FixedSum> received;  // 3 per patch
  std::vector<FixedSum> direct;    // 3 per patch
  std::vector<ShotEnergy> energy;  // per shooter of the part (partShooters order)
};

// Throws RadiosityError for a part outside the split or a shooter that is not a group.
RoundPartial shootPartial(const PatchMesh& mesh, const FormFactorRows& rows,
                          const RoundInput& input, uint32_t part, uint32_t parts);

// The round's delta from the parts 0..parts-1 of one split, each once (in any order).
// Throws RadiosityError naming the missing, repeated or mismatched part.
RoundDelta mergePartials(const RoundInput& input, std::vector<RoundPartial> partials,
                         size_t patchCount);

std::vector<uint8_t> serializeRoundInput(const RoundInput& input);
// `shooterCount`: the mesh's shooter groups, which the shooters must be among.
RoundInput deserializeRoundInput(const std::vector<uint8_t>& bytes, size_t shooterCount);
std::vector<uint8_t> serializeRoundPartial(const RoundPartial& partial);
// Checks key, round and part against what the master expects, and every count.
RoundPartial deserializeRoundPartial(const std::vector<uint8_t>& bytes, const RoundInput& input,
                                     uint32_t part, uint32_t parts, size_t patchCount);

}  // namespace tessera::radiosity
