// Shooting rounds across the wire: a round computed from a deserialised task and shipped back as
// bytes gives exactly the delta a local round gives, and damaged or foreign bytes are refused.
#include "renderer/radiosity/round_serialization.h"

#include <gtest/gtest.h>

#include <cstring>

#include "renderer/radiosity/radiosity_error.h"
#include "renderer/radiosity/solution_key.h"
#include "test_scenes.h"

namespace tessera::radiosity::testing {
namespace {

TEST(RoundSerialization, RemoteRoundEqualsLocalRound) {
  RadiositySettings s;
  s.patchSize = 0.3;
  s.hemicubeResolution = 32;
  const auto room = cornellLikeRoom();
  PatchedScene scene(room, s);
  const FormFactorRows rows(*scene.calculator, scene.mesh.shooters.size(),
                            scene.mesh.patches.size(), s.rowCacheBytes);
  RadiosityState state = RadiosityState::initial(scene.mesh);
  applyRound(scene.mesh, state,
             shootRound(scene.mesh, rows, state, chooseShooters(scene.mesh, state, 2)));

  RoundTask task{solutionKey(room, s), state, chooseShooters(scene.mesh, state, 3)};
  const RoundDelta local = shootRound(scene.mesh, rows, state, task.shooters);

  // The worker: task bytes in, delta bytes out.
  const RoundTask received = deserializeRoundTask(serializeRoundTask(task));
  EXPECT_EQ(received.shooters, task.shooters);
  const auto reply = serializeRoundDelta(
      received.key, shootRound(scene.mesh, rows, received.state, received.shooters));
  const RoundDelta remote = deserializeRoundDelta(reply, task.key);

  EXPECT_EQ(reply, serializeRoundDelta(task.key, local));
  ASSERT_EQ(remote.received.size(), local.received.size());
  EXPECT_EQ(0, std::memcmp(remote.received.data(), local.received.data(),
                           local.received.size() * sizeof(RgbD)));
  EXPECT_EQ(remote.energy.size(), 3u);
  EXPECT_EQ(remote.energy[1].leaving, local.energy[1].leaving);
}

TEST(RoundSerialization, RefusesDamagedAndForeignBytes) {
  RadiosityState state;
  state.radiosity = state.unshot = state.unshotEmission = state.direct = {RgbD(1.0), RgbD(2.0)};
  const auto bytes = serializeRoundTask({42, state, {1}});
  for (size_t size = 0; size < bytes.size(); ++size)
    EXPECT_THROW(deserializeRoundTask(std::vector<uint8_t>(bytes.begin(), bytes.begin() + size)),
                 RadiosityError);
  // A shooter that is not a patch.
  EXPECT_THROW(deserializeRoundTask(serializeRoundTask({42, state, {2}})), RadiosityError);
  // A NaN in the state.
  state.unshot[1].y = std::numeric_limits<double>::quiet_NaN();
  try {
    deserializeRoundTask(serializeRoundTask({42, state, {1}}));
    FAIL();
  } catch (const RadiosityError& e) {
    EXPECT_NE(std::string(e.what()).find("'unshot'"), std::string::npos) << e.what();
  }
  RoundDelta delta;
  delta.received = delta.receivedDirect = {RgbD(0.5)};
  delta.shooters = {0};
  delta.energy = {ShotEnergy{}};
  const auto deltaBytes = serializeRoundDelta(7, delta);
  EXPECT_NO_THROW(deserializeRoundDelta(deltaBytes, 7));
  try {
    deserializeRoundDelta(deltaBytes, 8);
    FAIL();
  } catch (const RadiosityError& e) {
    EXPECT_NE(std::string(e.what()).find("another scene"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace tessera::radiosity::testing
