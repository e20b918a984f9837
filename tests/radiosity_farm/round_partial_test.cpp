// Rounds split into parts merge to the same bits as the whole round, in any order; the bytes
// that travel are checked.
#include "renderer/radiosity/round_partial.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <random>

#include "renderer/radiosity/form_factor_calculator.h"
#include "renderer/radiosity/patch_scene.h"
#include "renderer/radiosity/prepared_solve.h"
#include "renderer/radiosity/progress_serialization.h"
#include "renderer/radiosity/radiosity_error.h"

namespace tessera::radiosity {
namespace {

RadiositySurface quad(Imath::V3f corner, Imath::V3f edge1, Imath::V3f edge2, Imath::C3f rho,
                      Imath::C3f emission) {
  RadiositySurface s;
  s.positions = {corner, corner + edge1, corner + edge1 + edge2, corner + edge2};
  s.triangles = {{0, 1, 2}, {0, 2, 3}};
  s.reflectivity = rho;
  s.emission = emission;
  return s;
}

// A unit box open at nothing: a light on the ceiling, grey walls, one red wall.
std::vector<RadiositySurface> box() {
  const Imath::C3f grey(0.7f, 0.7f, 0.7f), red(0.7f, 0.15f, 0.1f), none(0, 0, 0);
  return {quad({0, 0, 0}, {0, 0, 1}, {1, 0, 0}, grey, none),
          quad({0, 1, 0}, {1, 0, 0}, {0, 0, 1}, grey, Imath::C3f(3, 3, 3)),
          quad({0, 0, 1}, {0, 1, 0}, {1, 0, 0}, grey, none),
          quad({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, grey, none),
          quad({1, 0, 0}, {0, 0, 1}, {0, 1, 0}, red, none),
          quad({0, 0, 0}, {0, 1, 0}, {0, 0, 1}, grey, none)};
}

struct Box {
  RadiositySettings settings;
  PatchMesh mesh;
  std::unique_ptr<PatchScene> scene;
  std::unique_ptr<FormFactorCalculator> calculator;
  std::unique_ptr<FormFactorRows> rows;
  // `group`: shooter groups of group x group patch cells (1: every patch shoots).
  explicit Box(int group = 1) {
    settings.patchSize = 0.25;
    settings.hemicubeResolution = 32;
    settings.shooterGroup = group;
    mesh = buildPatchMesh(box(), settings.patchSize, settings.maxPatches, group);
    scene = std::make_unique<PatchScene>(mesh);
    calculator = makeFormFactorCalculator(*scene, settings);
    rows = std::make_unique<FormFactorRows>(*calculator, mesh.shooters.size(), mesh.patches.size(),
                                            size_t{64} << 20);
  }
};

std::vector<uint8_t> deltaBytes(const RoundDelta& d) {
  std::vector<uint8_t> bytes(d.received.size() * 2 * sizeof(RgbD));
  std::memcpy(bytes.data(), d.received.data(), d.received.size() * sizeof(RgbD));
  std::memcpy(bytes.data() + d.received.size() * sizeof(RgbD), d.receivedDirect.data(),
              d.received.size() * sizeof(RgbD));
  return bytes;
}

std::vector<uint8_t> energyBytes(const RoundDelta& d) {
  std::vector<uint8_t> bytes(d.energy.size() * sizeof(ShotEnergy));
  std::memcpy(bytes.data(), d.energy.data(), bytes.size());
  return bytes;
}

void expectAnySplitGivesTheBitsOfTheWholeRound(int group) {
  Box b(group);
  RadiosityState state = RadiosityState::initial(b.mesh);
  // Two rounds in, so that many patches carry unshot light of different magnitudes.
  for (int round = 0; round < 2; ++round)
    applyRound(b.mesh, state,
               shootRound(b.mesh, *b.rows, state, chooseShooters(b.mesh, state, 24)));
  const RoundInput input = makeRoundInput(b.mesh, 7, 2, state, chooseShooters(b.mesh, state, 24));
  ASSERT_EQ(input.shooters.size(), 24u);
  const RoundDelta wholeDelta = shootRound(b.mesh, *b.rows, state, input.shooters);
  const auto whole = deltaBytes(wholeDelta);
  std::mt19937 random(5);
  for (uint32_t split : {1u, 2u, 3u, 5u, 8u, 24u, 31u}) {
    std::vector<RoundPartial> parts;
    size_t shooters = 0;
    for (uint32_t part = 0; part < split; ++part) {
      shooters += partShooters(input, part, split).size();
      // Through the bytes a worker would send.
      const auto bytes = serializeRoundPartial(shootPartial(b.mesh, *b.rows, input, part, split));
      parts.push_back(deserializeRoundPartial(bytes, input, part, split, b.mesh.patches.size()));
    }
    EXPECT_EQ(shooters, input.shooters.size()) << "every shooter in exactly one part";
    std::shuffle(parts.begin(), parts.end(), random);
    const RoundDelta merged = mergePartials(input, parts, b.mesh.patches.size());
    EXPECT_EQ(deltaBytes(merged), whole) << split << " parts";
    EXPECT_EQ(energyBytes(merged), energyBytes(wholeDelta)) << split << " parts";
    EXPECT_EQ(merged.shooters, input.shooters);
  }
}

TEST(RoundPartial, AnySplitInAnyOrderGivesTheBitsOfTheWholeRound) {
  expectAnySplitGivesTheBitsOfTheWholeRound(1);
}

// Grouped shooters (2 x 2 cells: a quarter as many shooters, the light's patches alone) travel
// as group ids and merge the same way.
TEST(RoundPartial, AnySplitOfAGroupedRoundGivesTheBitsOfTheWholeRound) {
  const Box grouped(2);
  ASSERT_LT(grouped.mesh.shooters.size(), grouped.mesh.patches.size() / 2);
  expectAnySplitGivesTheBitsOfTheWholeRound(2);
}

TEST(RoundPartial, APatchIsInTheSamePartOfASplitInEveryRound) {
  Box b;
  RadiosityState state = RadiosityState::initial(b.mesh);
  const RoundInput first = makeRoundInput(b.mesh, 7, 0, state, chooseShooters(b.mesh, state, 12));
  applyRound(b.mesh, state, shootRound(b.mesh, *b.rows, state, first.shooters));
  const RoundInput second = makeRoundInput(b.mesh, 7, 1, state, chooseShooters(b.mesh, state, 12));
  for (const RoundInput* input : {&first, &second})
    for (uint32_t part = 0; part < 3; ++part)
      for (uint32_t k : partShooters(*input, part, 3))
        EXPECT_EQ(static_cast<uint32_t>(input->shooters[k]) % 3, part);
}

TEST(RoundPartial, PlainDoubleSumsWouldDependOnTheSplit) {
  // Why the fixed point: adding the two halves' double sums differs from one running sum.
  const double a = 0.1, b = 0.2, c = 0.3;
  EXPECT_NE((a + b) + c, a + (b + c));
}

TEST(RoundPartial, MergeRefusesMissingRepeatedAndForeignParts) {
  Box b;
  const RadiosityState state = RadiosityState::initial(b.mesh);
  const RoundInput input = makeRoundInput(b.mesh, 7, 0, state, chooseShooters(b.mesh, state, 4));
  ASSERT_GE(input.shooters.size(), 2u);
  const size_t patches = b.mesh.patches.size();
  const auto first = shootPartial(b.mesh, *b.rows, input, 0, 2);
  const auto second = shootPartial(b.mesh, *b.rows, input, 1, 2);
  const auto ofThree = shootPartial(b.mesh, *b.rows, input, 1, 3);
  EXPECT_THROW(mergePartials(input, {first}, patches), RadiosityError);
  EXPECT_THROW(mergePartials(input, {first, first}, patches), RadiosityError);
  EXPECT_THROW(mergePartials(input, {first, ofThree}, patches), RadiosityError);
  EXPECT_THROW(mergePartials(input, {}, patches), RadiosityError);
  RoundInput other = input;
  other.round = 1;
  EXPECT_THROW(mergePartials(other, {first, second}, patches), RadiosityError);
  EXPECT_NO_THROW(mergePartials(input, {second, first}, patches));
  const auto bytes = serializeRoundPartial(second);
  EXPECT_THROW(deserializeRoundPartial(bytes, input, 0, 2, patches), RadiosityError);
  EXPECT_THROW(deserializeRoundPartial(bytes, input, 1, 3, patches), RadiosityError);
  EXPECT_THROW(deserializeRoundPartial(bytes, other, 1, 2, patches), RadiosityError);
  auto truncated = bytes;
  truncated.resize(bytes.size() / 2);
  EXPECT_THROW(deserializeRoundPartial(truncated, input, 1, 2, patches), RadiosityError);
  EXPECT_THROW(shootPartial(b.mesh, *b.rows, input, 2, 2), RadiosityError);
  EXPECT_THROW(shootPartial(b.mesh, *b.rows, input, 0, 0), RadiosityError);
}

TEST(RoundPartial, InputAndProgressSurviveTheirBytes) {
  Box b;
  RadiosityState state = RadiosityState::initial(b.mesh);
  applyRound(b.mesh, state, shootRound(b.mesh, *b.rows, state, chooseShooters(b.mesh, state, 8)));
  const RoundInput input = makeRoundInput(b.mesh, 9, 1, state, chooseShooters(b.mesh, state, 8));
  const RoundInput back = deserializeRoundInput(serializeRoundInput(input), b.mesh.patches.size());
  EXPECT_EQ(back.shooters, input.shooters);
  EXPECT_EQ(back.exponent(), input.exponent());
  EXPECT_EQ(serializeRoundInput(back), serializeRoundInput(input));
  ProgressiveProgress progress;
  progress.state = state;
  progress.shots = 8;
  progress.rounds = 1;
  progress.emitted = 12.5;
  progress.unshot = 3.25;
  const auto bytes = serializeProgress(9, progress);
  EXPECT_EQ(serializeProgress(9, deserializeProgress(bytes, 9, b.mesh.patches.size())), bytes);
  EXPECT_THROW(deserializeProgress(bytes, 8, b.mesh.patches.size()), RadiosityError);
  EXPECT_THROW(deserializeProgress(bytes, 9, b.mesh.patches.size() + 1), RadiosityError);
}

// A master's progress saved by a build before the shot and landed power (version 1: the same
// layout without those two doubles) still resumes, with none of either; version 3 does not.
TEST(RoundPartial, ProgressOfVersionOneResumesWithoutLandedPower) {
  Box b;
  ProgressiveProgress progress;
  progress.state = RadiosityState::initial(b.mesh);
  progress.shots = 8;
  progress.rounds = 1;
  progress.emitted = 12.5;
  progress.unshot = 3.25;
  progress.shotPower = 7.0;
  progress.landedPower = 5.0;
  const std::vector<uint8_t> v2 = serializeProgress(9, progress);
  // magic (8), version (4), key and four counts or powers (5 x 8), then the two new doubles.
  constexpr size_t kVersionAt = 8, kNewAt = 8 + 4 + 5 * 8;
  std::vector<uint8_t> v1;
  for (size_t i = 0; i < v2.size(); ++i)
    if (i < kNewAt || i >= kNewAt + 16) v1.push_back(v2[i]);
  const uint32_t one = 1, three = 3;
  std::memcpy(v1.data() + kVersionAt, &one, sizeof one);
  const ProgressiveProgress back = deserializeProgress(v1, 9, b.mesh.patches.size());
  EXPECT_EQ(back.shots, 8);
  EXPECT_EQ(back.rounds, 1);
  EXPECT_EQ(back.emitted, 12.5);
  EXPECT_EQ(back.unshot, 3.25);
  EXPECT_EQ(back.shotPower, 0.0);
  EXPECT_EQ(back.landedPower, 0.0);
  EXPECT_EQ(back.state.unshot, progress.state.unshot);
  std::vector<uint8_t> v3 = v2;
  std::memcpy(v3.data() + kVersionAt, &three, sizeof three);
  EXPECT_THROW(deserializeProgress(v3, 9, b.mesh.patches.size()), RadiosityError);
}

// What a worker prepares for the master travels whole: every patch, vertex and layout entry
// comes back with the same bits, and damaged bytes are refused with the field named.
TEST(RoundPartial, APreparedSolveSurvivesItsBytesAndDamageIsRefused) {
  Box b;
  PreparedSolve prepared;
  prepared.needed = true;
  prepared.key = 0x1234;
  prepared.settings = b.settings;
  prepared.mesh = b.mesh;
  prepared.pointIrradiance.assign(b.mesh.patches.size(), RgbD(0.5, 0.25, 0.125));
  const std::vector<uint8_t> bytes = serializePreparedSolve(prepared);
  const PreparedSolve back = deserializePreparedSolve(bytes);
  EXPECT_EQ(serializePreparedSolve(back), bytes);
  ASSERT_EQ(back.mesh.patches.size(), b.mesh.patches.size());
  // Round 0 from the shipped mesh is round 0 from the original, bit for bit.
  const RadiosityState here = RadiosityState::initial(b.mesh, prepared.pointIrradiance);
  const RadiosityState there = RadiosityState::initial(back.mesh, back.pointIrradiance);
  EXPECT_EQ(
      serializeRoundInput(makeRoundInput(b.mesh, 1, 0, here, chooseShooters(b.mesh, here, 8))),
      serializeRoundInput(
          makeRoundInput(back.mesh, 1, 0, there, chooseShooters(back.mesh, there, 8))));
  EXPECT_EQ(back.mesh.layout.size(), b.mesh.layout.size());
  EXPECT_EQ(back.mesh.vertexPositions, b.mesh.vertexPositions);
  EXPECT_FALSE(deserializePreparedSolve(serializePreparedSolve({})).needed);

  std::vector<uint8_t> truncated(bytes.begin(), bytes.end() - 5);
  EXPECT_THROW(deserializePreparedSolve(truncated), RadiosityError);
  // A patch naming a vertex the mesh does not have.
  PreparedSolve broken = prepared;
  broken.mesh.patches[3].vertices[1] = static_cast<uint32_t>(b.mesh.vertexPositions.size());
  try {
    deserializePreparedSolve(serializePreparedSolve(broken));
    ADD_FAILURE() << "a patch's vertex out of range was read";
  } catch (const RadiosityError& error) {
    EXPECT_NE(std::string(error.what()).find("patch 3: vertex"), std::string::npos) << error.what();
  }
  broken = prepared;
  broken.mesh.patches[0].reflectivity = Imath::C3f(1.5f, 0, 0);
  EXPECT_THROW(deserializePreparedSolve(serializePreparedSolve(broken)), RadiosityError);
}

// The master groups the shooters of the mesh it was sent as the worker grouped its own: the
// same groups, so the same round inputs.
TEST(RoundPartial, APreparedGroupedSolveHasTheWorkersGroups) {
  const Box b(2);
  PreparedSolve prepared;
  prepared.needed = true;
  prepared.key = 0x1234;
  prepared.settings = b.settings;
  prepared.mesh = b.mesh;
  const PreparedSolve back = deserializePreparedSolve(serializePreparedSolve(prepared));
  EXPECT_EQ(back.settings.shooterGroup, 2);
  EXPECT_EQ(back.mesh.shooters.members, b.mesh.shooters.members);
  EXPECT_EQ(back.mesh.shooters.groupOf, b.mesh.shooters.groupOf);
  RadiosityState state = RadiosityState::initial(b.mesh);
  applyRound(b.mesh, state, shootRound(b.mesh, *b.rows, state, chooseShooters(b.mesh, state, 4)));
  EXPECT_EQ(
      serializeRoundInput(makeRoundInput(b.mesh, 1, 1, state, chooseShooters(b.mesh, state, 8))),
      serializeRoundInput(
          makeRoundInput(back.mesh, 1, 1, state, chooseShooters(back.mesh, state, 8))));
}

}  // namespace
}  // namespace tessera::radiosity
