// `tessera scene-files SCENE`: the files a scene needs as the renderer lists them
// (renderer/scene_files.h), with role, size and content hash, and with --json the scene as
// `submit` would send it (the render flags applied). Clients in other languages call it instead of
// keeping a list of their own, and it checks a scene locally before anything is uploaded. With
// --frames alone (no scene) it reads only the frame spec, so clients parse specs as `submit` does.
#include <fmt/format.h>
#include <google/protobuf/struct.pb.h>
#include <google/protobuf/util/json_util.h>

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <iterator>
#include <memory>
#include <optional>
#include <sstream>

#include "node/cli/adaptive_options.h"
#include "node/cli/commands.h"
#include "node/cli/frame_spec.h"
#include "node/cli/hashed_scene_files.h"
#include "node/cli/render_options.h"
#include "renderer/scene_error.h"
#include "renderer/scene_loader.h"

namespace tessera::node {
namespace {

struct SceneFilesArgs {
  std::string scene;  // a file, or "-": text format on stdin
  std::string root;
  std::string frames;
  RenderOverrides overrides;
  AdaptiveOptions adaptive;
  bool json = false;
  bool noFiles = false;
};

std::string jsonString(const std::string& text) {
  google::protobuf::Value value;
  value.set_string_value(text);
  std::string json;
  if (!google::protobuf::util::MessageToJsonString(value, &json).ok())
    throw std::runtime_error(fmt::format("cannot print '{}' as JSON (not UTF-8?)", text));
  return json;
}

// Only the fields set, so that a client parsing it back gets the same message, field presence
// included.
std::string messageJson(const google::protobuf::Message& message) {
  google::protobuf::util::JsonPrintOptions options;
  options.preserve_proto_field_names = true;
  std::string json;
  const auto status = google::protobuf::util::MessageToJsonString(message, &json, options);
  if (!status.ok()) throw std::runtime_error("cannot print JSON: " + status.ToString());
  return json;
}

struct Listed {
  std::string path, role, file, field;
  HashedFile hash;
};

std::string toJson(const Listed& f) {
  return fmt::format(
      R"({{"path":{},"role":"{}","file":{},"field":{},"size":{},"content_hash":"{}"}})",
      jsonString(f.path), f.role, jsonString(f.file), jsonString(f.field), f.hash.size,
      f.hash.contentHash);
}

std::string frameList(const std::vector<int>& frames) {
  std::string list;
  for (int frame : frames) list += (list.empty() ? "" : ",") + std::to_string(frame);
  return list;
}

std::vector<int> readFrames(const std::string& spec) {
  try {
    return parseFrameSpec(spec);
  } catch (const std::invalid_argument& bad) {
    throw CLI::ValidationError("--frames", bad.what());
  }
}

void run(const SceneFilesArgs& args) {
  if (args.scene.empty()) {
    const std::vector<int> frames = readFrames(args.frames);
    if (args.json)
      std::printf("{\"frames\":[%s]}\n", frameList(frames).c_str());
    else
      std::printf("%s\n", frameList(frames).c_str());
    return;
  }
  const bool fromStdin = args.scene == "-";
  v1::Scene scene;
  if (fromStdin) {
    const std::string text{std::istreambuf_iterator<char>(std::cin), {}};
    scene = parseScene(text, "<stdin>");
  } else {
    scene = loadSceneFile(args.scene);
  }
  applyOverrides(args.overrides, scene);
  const std::optional<v1::AdaptiveSampling> adaptive = adaptiveSampling(args.adaptive);
  const std::vector<int> frames =
      args.frames.empty() ? std::vector<int>{} : readFrames(args.frames);
  const std::filesystem::path root =
      std::filesystem::absolute(!args.root.empty() ? std::filesystem::path(args.root)
                                : fromStdin        ? std::filesystem::current_path()
                                            : std::filesystem::path(args.scene).parent_path())
          .lexically_normal();
  std::vector<Listed> listed;
  // Besides the files: what else `submit` makes of the flags, for a client to send as it would.
  const std::string tail =
      fmt::format(R"("frames":[{}],"adaptive":{},"scene":{})", frameList(frames),
                  adaptive ? messageJson(*adaptive) : std::string("null"), messageJson(scene));
  if (args.noFiles) {
    std::printf("{\"root\":%s,\"files\":[],%s}\n", jsonString(root.string()).c_str(), tail.c_str());
    return;
  }
  // The scene file itself travels inside the job, not as an asset; it is listed so that a client
  // knows every file the job was made from.
  if (!fromStdin) {
    const std::filesystem::path file = std::filesystem::absolute(args.scene).lexically_normal();
    listed.push_back({args.scene, "scene", file.string(), "", hashFile(file)});
  }
  for (HashedSceneFile& needed : hashSceneFiles(scene, root))
    listed.push_back({needed.file.path, roleName(needed.file.role), needed.file.file.string(),
                      needed.file.field, needed.hash});
  if (!args.json) {
    for (const Listed& f : listed)
      std::printf("%-11s %10llu %s %s\n", f.role.c_str(),
                  static_cast<unsigned long long>(f.hash.size), f.hash.contentHash.c_str(),
                  f.path.c_str());
    return;
  }
  std::string files;
  for (const Listed& f : listed) files += (files.empty() ? "" : ",") + toJson(f);
  std::printf("{\"root\":%s,\"files\":[%s],%s}\n", jsonString(root.string()).c_str(), files.c_str(),
              tail.c_str());
}

}  // namespace

void registerSceneFilesCommand(CLI::App& app, int& exitCode) {
  auto args = std::make_shared<SceneFilesArgs>();
  CLI::App* cmd = app.add_subcommand(
      "scene-files",
      "List the files a scene needs (role, size, SHA-256, path), as the renderer and `submit` "
      "list them; refuse a bad scene naming its file and line or field");
  cmd->add_option("scene", args->scene,
                  "Scene file (.txtpb, .json, .obj), or - for text format on stdin; without one, "
                  "--frames alone prints the frames of its spec");
  CLI::Option* frames =
      cmd->add_option("--frames", args->frames,
                      "A frame spec to check and, with --json, list as `submit` reads it");
  cmd->add_option("--root", args->root,
                  "Directory the scene's paths are relative to (default: the scene file's, for - "
                  "the current directory)");
  addRenderOverrideFlags(*cmd, args->overrides);
  addAdaptiveFlags(*cmd, args->adaptive);
  cmd->add_flag("--no-files", args->noFiles,
                "With --json: only the scene and frames (its files are on the master, as for "
                "`submit --asset-root`)");
  cmd->add_flag("--json", args->json,
                "One line of JSON: root, files [{path, role, file, field, size, content_hash}], "
                "frames, adaptive (JobSpec.adaptive or null), and scene (the Scene with the "
                "flags applied, as submit sends it)");
  cmd->callback([cmd, frames, args, &exitCode] {
    if (args->scene.empty()) {
      if (frames->count() == 0)
        throw CLI::RequiredError("scene (or --frames SPEC alone, to read a frame spec)");
      for (const CLI::Option* option : cmd->get_options())
        if (option != frames && option->get_name() != "--json" && option->count() > 0)
          throw CLI::ValidationError(option->get_name(), "needs a scene");
    }
    if (args->noFiles && !args->json) throw CLI::ValidationError("--no-files", "needs --json");
    try {
      run(*args);
      exitCode = 0;
    } catch (const SceneError&) {
      exitCode = 2;
      throw;
    } catch (const std::invalid_argument&) {
      exitCode = 2;
      throw;
    }
  });
}

}  // namespace tessera::node
