#pragma once
// Assets in: the files a scene needs (the one list, renderer/scene_files.h) hashed on the client,
// the master asked which it lacks, and only those uploaded in chunks; the job then names them by
// path and hash (JobSpec.uploaded_assets), so `tessera submit SCENE` works from any directory.
#include <cstdint>
#include <filesystem>
#include <vector>

#include "node/cli/farm_client.h"
#include "tessera/v1/scene.pb.h"

namespace tessera::node {

struct UploadReport {
  int files = 0;     // the scene needs
  int uploaded = 0;  // the master lacked
  uint64_t bytesUploaded = 0;
};

// The scene's files beneath `sceneDirectory`, uploaded where the master lacks them. Throws
// SceneError naming the scene field of a missing file, FarmCallError when the master refuses.
std::vector<v1::AssetRef> uploadSceneAssets(FarmClient& client, const v1::Scene& scene,
                                            const std::filesystem::path& sceneDirectory,
                                            UploadReport* report = nullptr);

}  // namespace tessera::node
