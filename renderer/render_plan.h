#pragma once
// The plan stage: what the renderer models for one frame and why, decided once from the scene
// and a summary of its geometry. Nothing is traced or solved to make it: `tessera plan` prints
// it without building a BVH or a radiosity solution.
#include <cstdint>
#include <string>
#include <vector>

namespace tessera {

namespace v1 {
class Scene;
}
struct SceneGeometry;

// `auto` picks the cheap hybrid below kAutoGatherMinSamples samples per pixel, the hybrid with a
// final gather (one traced diffuse bounce, radiosity beyond) from there up to
// kAutoHybridMaxSamples, and the path tracer above, where its noise falls below the gathering
// hybrid's bias (about 5e-5 relMSE on the Cornell box; docs/PERFORMANCE.md).
inline constexpr uint32_t kAutoGatherMinSamples = 64;
inline constexpr uint32_t kAutoHybridMaxSamples = 1024;
// The cheap hybrid's radiosity defaults, for the fields the scene leaves unset: patches of
// 1/kHybridPatchDivisor of the surfaces' diagonal, a coarse hemicube, an early stop. One
// hemicube of 12 pixels (432 rays a row) renders the Cornell box closer to Cycles than 4 x 4
// hemicubes of 8 pixels each (3,072 rays): at this patch size the sub-hemicubes' coarse
// angular sampling cost more than integrating over the shooter's area gained
// (docs/PERFORMANCE.md, "A cheap hybrid").
inline constexpr double kHybridPatchDivisor = 8.0;
inline constexpr int kHybridHemicubeResolution = 12;
inline constexpr int kHybridHemicubeOrigins = 1;
inline constexpr double kHybridShootingThreshold = 0.01;
// Shooter groups (Cohen et al.'s substructuring, radiosity/shooter_groups.h) are off: groups of
// 2 x 2 patches cut the solve's CPU 3x but doubled the cheap hybrid's bias on the Cornell box
// (relMSE against Cycles at 63 spp 8.0e-4 against 4.0e-4) and in HybridBias' rooms
// (docs/PERFORMANCE.md, "Grouped shooters").
inline constexpr int kHybridShooterGroup = 1;

// The integrator kinds after the plan has resolved "auto".
enum class IntegratorKind { kDistributed, kPath, kRadiosity, kHybrid };

// The frame's shutter interval in seconds.
struct ShutterInterval {
  double open = 0, close = 0;
};
ShutterInterval frameShutter(const v1::Scene& scene, int frame);

// What the plan needs to know of the frame's built geometry.
struct GeometrySummary {
  int movingObjects = 0;           // objects that get motion geometry
  int pointLights = 0;             // point and spot lights
  int areaLights = 0;              // rectangle, disk and sphere lights, emissive triangles
  bool anyDiffuse = false;         // some object reflects diffusely
  bool radiosityEmitters = false;  // static emissive triangles or point/spot lights to shoot from
  int surfaceDetailMaterials = 0;  // materials with textures, bumps or anisotropic gloss
  // Radiosity patches, from the triangles' edges: at the scene's patch_size (1/16 of the
  // diagonal when unset) and at the cheap hybrid's (1/kHybridPatchDivisor when unset).
  int64_t estimatedPatches = 0;
  int64_t estimatedCheapPatches = 0;
};

// Counts over the scene's own objects (not the light geometry appended after them).
GeometrySummary summarizeGeometry(const v1::Scene& scene, const SceneGeometry& geometry);

struct RenderPlan {
  IntegratorKind integrator = IntegratorKind::kDistributed;
  bool radiosity = false;             // the frame takes a radiosity solution as input
  bool cheapRadiosity = false;        // with the cheap hybrid's defaults (auto, few samples)
  uint32_t gatherBounces = 0;         // hybrid: diffuse bounces traced before radiosity is read
  std::vector<std::string> notes;     // one line per decision, with its reason
  std::vector<std::string> channels;  // the EXR channels, as outputChannels
  int movingObjects = 0;
  bool cameraMoves = false;
  bool lensSampling = false;
  bool needsRadiosity = false;  // diffuse surfaces and lights: interreflection to model
  int pointLights = 0, areaLights = 0;
};

// A pure function of its arguments.
RenderPlan planFrame(const v1::Scene& scene, int frame, const GeometrySummary& geometry);

// Channels a tile carries: "R","G","B","A" then the layers asked for in render.output.channels.
std::vector<std::string> outputChannels(const v1::Scene& scene);

}  // namespace tessera
