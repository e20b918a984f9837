#pragma once
// Reading scene files: protobuf text format (.txtpb, .pbtxt, .textproto), protobuf JSON (.json),
// or a bare OBJ (.obj) which becomes a scene with a default camera framing its bounds.
#include <filesystem>
#include <string>

#include "tessera/v1/scene.pb.h"

namespace tessera {

// Parses and validates. Throws SceneError naming file:line:column or the field path.
v1::Scene loadSceneFile(const std::filesystem::path& path);

// Parses text format (or JSON when `json`); `displayName` is used in messages.
v1::Scene parseScene(const std::string& text, const std::string& displayName, bool json = false);

// A scene for an OBJ file: the OBJ as one object, a camera framing its bounding box from -z.
v1::Scene sceneForObj(const std::filesystem::path& objPath);

// Semantic checks; messages name the field path, e.g. "objects[3].material.ior must be >= 1".
void validateScene(const v1::Scene& scene, const std::string& displayName);

// Effective settings with defaults filled in (unset optional fields get their documented values).
struct EffectiveSettings {
  uint32_t samplesPerPixel = 16;
  uint32_t pixelGrid = 4;
  double adaptiveThreshold = 0.0;
  uint32_t adaptiveMaxSamples = 64;
  uint32_t maxDepth = 8;
  uint64_t seed = 0;
  uint32_t tileSize = 64;
  uint32_t lightZones = 16;
};
EffectiveSettings effectiveSettings(const v1::Scene& scene);

}  // namespace tessera
