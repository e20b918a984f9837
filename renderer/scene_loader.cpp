#include "renderer/scene_loader.h"

#include <Imath/ImathBox.h>
#include <fmt/format.h>
#include <google/protobuf/io/tokenizer.h>
#include <google/protobuf/text_format.h>
#include <google/protobuf/util/json_util.h>

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include "renderer/obj_import.h"
#include "renderer/scene_error.h"

namespace tessera {
namespace {

// Collects the first parse error with its 1-based line and column.
class FirstErrorCollector : public google::protobuf::io::ErrorCollector {
 public:
  void AddError(int line, google::protobuf::io::ColumnNumber column,
                const std::string& message) override {
    if (!hasError) {
      hasError = true;
      errorLine = line;
      text = fmt::format("line {}, column {}: {}", line + 1, column + 1, message);
    }
  }
  void AddWarning(int, google::protobuf::io::ColumnNumber, const std::string&) override {}
  bool hasError = false;
  int errorLine = -1;
  std::string text;
};

// The source line an error points at, trimmed, so the message shows the field it is about.
std::string sourceLine(const std::string& text, int line) {
  std::istringstream in(text);
  std::string l;
  for (int i = 0; std::getline(in, l); ++i)
    if (i == line) {
      auto b = l.find_first_not_of(" \t");
      auto e = l.find_last_not_of(" \t\r");
      return b == std::string::npos ? "" : l.substr(b, e - b + 1);
    }
  return "";
}

std::string readFile(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec))
    throw SceneError(fmt::format("{}: no such file", path.string()));
  if (std::filesystem::is_directory(path, ec))
    throw SceneError(fmt::format("{}: is a directory, expected a scene file", path.string()));
  std::ifstream in(path, std::ios::binary);
  if (!in) throw SceneError(fmt::format("{}: cannot be opened for reading", path.string()));
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Field-path checks accumulate the first failure with a readable path.
class Checker {
 public:
  explicit Checker(std::string file) : file_(std::move(file)) {}
  void fail(const std::string& path, const std::string& what) const {
    throw SceneError(fmt::format("{}: {} {}", file_, path, what));
  }
  void finite(const std::string& path, double v) const {
    if (!std::isfinite(v)) fail(path, "must be a finite number");
  }
  void vec(const std::string& path, const v1::Vec3& v) const {
    finite(path + ".x", v.x());
    finite(path + ".y", v.y());
    finite(path + ".z", v.z());
  }
  void nonZero(const std::string& path, const v1::Vec3& v) const {
    vec(path, v);
    if (v.x() == 0 && v.y() == 0 && v.z() == 0) fail(path, "must not be the zero vector");
  }
  void color(const std::string& path, const v1::Rgb& c, double lo, double hi) const {
    const double vals[3] = {c.r(), c.g(), c.b()};
    const char* names[3] = {"r", "g", "b"};
    for (int i = 0; i < 3; ++i) {
      std::string p = path + "." + names[i];
      finite(p, vals[i]);
      if (vals[i] < lo || vals[i] > hi)
        fail(p, fmt::format("must be in [{}, {}] (got {})", lo, hi, vals[i]));
    }
  }
  void transform(const std::string& path, const v1::Transform& t) const {
    vec(path + ".translate", t.translate());
    vec(path + ".rotate_axis", t.rotate_axis());
    finite(path + ".rotate_degrees", t.rotate_degrees());
    if (t.rotate_degrees() != 0) nonZero(path + ".rotate_axis", t.rotate_axis());
    if (t.has_scale()) {
      vec(path + ".scale", t.scale());
      if (t.scale().x() == 0 || t.scale().y() == 0 || t.scale().z() == 0)
        fail(path + ".scale", "components must be non-zero");
    }
    if (t.matrix_size() != 0 && t.matrix_size() != 16)
      fail(path + ".matrix", fmt::format("must have 16 values (got {})", t.matrix_size()));
    for (int i = 0; i < t.matrix_size(); ++i)
      finite(fmt::format("{}.matrix[{}]", path, i), t.matrix(i));
  }
  void animation(const std::string& path, const v1::Animation& a) const {
    if (a.keyframes_size() == 1) fail(path + ".keyframes", "needs at least two keyframes");
    for (int i = 0; i < a.keyframes_size(); ++i) {
      std::string k = fmt::format("{}.keyframes[{}]", path, i);
      finite(k + ".time", a.keyframes(i).time());
      if (i > 0 && a.keyframes(i).time() <= a.keyframes(i - 1).time())
        fail(k + ".time", "must be greater than the previous keyframe's time");
      transform(k + ".transform", a.keyframes(i).transform());
    }
  }

 private:
  std::string file_;
};

void validateMaterial(const Checker& c, const std::string& p, const v1::Material& m) {
  c.color(p + ".diffuse", m.diffuse(), 0.0, 1.0);
  c.color(p + ".specular", m.specular(), 0.0, 1.0);
  c.color(p + ".transmission", m.transmission(), 0.0, 1.0);
  c.color(p + ".emission", m.emission(), 0.0, 1e30);
  c.finite(p + ".shininess", m.shininess());
  if (m.shininess() < 0) c.fail(p + ".shininess", "must be >= 0");
  if (m.has_ior()) {
    c.finite(p + ".ior", m.ior());
    if (m.ior() < 1.0) c.fail(p + ".ior", fmt::format("must be >= 1 (got {})", m.ior()));
  }
  c.finite(p + ".transmission_gloss", m.transmission_gloss());
  if (m.transmission_gloss() < 0) c.fail(p + ".transmission_gloss", "must be >= 0");
}

}  // namespace

v1::Scene parseScene(const std::string& text, const std::string& displayName, bool json) {
  v1::Scene scene;
  if (json) {
    google::protobuf::util::JsonParseOptions options;
    auto status = google::protobuf::util::JsonStringToMessage(text, &scene, options);
    if (!status.ok())
      throw SceneError(
          fmt::format("{}: invalid scene JSON: {}", displayName, std::string(status.message())));
  } else {
    google::protobuf::TextFormat::Parser parser;
    FirstErrorCollector errors;
    parser.RecordErrorsTo(&errors);
    if (!parser.ParseFromString(text, &scene)) {
      std::string where = errors.errorLine >= 0 ? sourceLine(text, errors.errorLine) : "";
      throw SceneError(fmt::format("{}: {}{}", displayName,
                                   errors.hasError ? errors.text : "invalid scene text",
                                   where.empty() ? "" : fmt::format(" (in: {})", where)));
    }
  }
  validateScene(scene, displayName);
  return scene;
}

v1::Scene loadSceneFile(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  for (auto& ch : ext) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  if (ext == ".obj") return sceneForObj(path);
  std::string text = readFile(path);
  if (ext == ".json") return parseScene(text, path.string(), true);
  if (ext == ".txtpb" || ext == ".pbtxt" || ext == ".textproto" || ext == ".txt")
    return parseScene(text, path.string(), false);
  throw SceneError(fmt::format("{}: unknown scene file type '{}' (expected .txtpb, .json or .obj)",
                               path.string(), ext));
}

v1::Scene sceneForObj(const std::filesystem::path& objPath) {
  ObjModel model = importObj(objPath);  // throws with the file and line on errors
  Imath::Box3f box;
  for (const auto& p : model.positions) box.extendBy(p);
  if (box.isEmpty()) throw SceneError(fmt::format("{}: has no vertices", objPath.string()));
  v1::Scene scene;
  auto* obj = scene.add_objects();
  obj->set_name(objPath.stem().string());
  obj->mutable_mesh()->set_path(objPath.filename().string());
  Imath::V3f center = box.center();
  Imath::V3f size = box.size();
  float radius = 0.5f * size.length();
  auto* cam = scene.mutable_camera();
  const double fov = 40.0;
  double dist = radius / std::sin(0.5 * fov * M_PI / 180.0);
  cam->mutable_position()->set_x(center.x);
  cam->mutable_position()->set_y(center.y);
  cam->mutable_position()->set_z(center.z - dist);
  cam->mutable_look_at()->set_x(center.x);
  cam->mutable_look_at()->set_y(center.y);
  cam->mutable_look_at()->set_z(center.z);
  cam->set_fov_degrees(fov);
  cam->set_width(512);
  cam->set_height(512);
  validateScene(scene, objPath.string());
  return scene;
}

void validateScene(const v1::Scene& scene, const std::string& displayName) {
  Checker c(displayName);
  const auto& cam = scene.camera();
  if (!scene.has_camera()) c.fail("camera", "is missing");
  c.vec("camera.position", cam.position());
  c.vec("camera.look_at", cam.look_at());
  if (cam.has_up()) c.nonZero("camera.up", cam.up());
  c.finite("camera.fov_degrees", cam.fov_degrees());
  if (!(cam.fov_degrees() > 0 && cam.fov_degrees() < 180))
    c.fail("camera.fov_degrees", fmt::format("must be in (0, 180) (got {})", cam.fov_degrees()));
  if (cam.width() < 1 || cam.width() > 65536)
    c.fail("camera.width", fmt::format("must be in [1, 65536] (got {})", cam.width()));
  if (cam.height() < 1 || cam.height() > 65536)
    c.fail("camera.height", fmt::format("must be in [1, 65536] (got {})", cam.height()));
  if (cam.keys_size() == 0 && cam.position().x() == cam.look_at().x() &&
      cam.position().y() == cam.look_at().y() && cam.position().z() == cam.look_at().z())
    c.fail("camera.look_at", "must differ from camera.position");
  for (int i = 0; i < cam.keys_size(); ++i) {
    std::string k = fmt::format("camera.keys[{}]", i);
    c.finite(k + ".time", cam.keys(i).time());
    c.vec(k + ".position", cam.keys(i).position());
    c.vec(k + ".look_at", cam.keys(i).look_at());
    if (i > 0 && cam.keys(i).time() <= cam.keys(i - 1).time())
      c.fail(k + ".time", "must be greater than the previous key's time");
  }
  const auto& lens = cam.lens();
  if (lens.has_aperture_radius()) {
    c.finite("camera.lens.aperture_radius", lens.aperture_radius());
    if (lens.aperture_radius() < 0) c.fail("camera.lens.aperture_radius", "must be >= 0");
  }
  if (lens.has_f_number()) {
    c.finite("camera.lens.f_number", lens.f_number());
    if (lens.f_number() <= 0) c.fail("camera.lens.f_number", "must be > 0");
    if (!(lens.focal_length() > 0))
      c.fail("camera.lens.focal_length", "must be > 0 when f_number is given");
  }
  bool hasAperture =
      (lens.has_aperture_radius() && lens.aperture_radius() > 0) || lens.has_f_number();
  c.finite("camera.lens.focus_distance", lens.focus_distance());
  if (hasAperture && !(lens.focus_distance() > 0))
    c.fail("camera.lens.focus_distance", "must be > 0 for a lens with an aperture");

  std::set<std::string> names;
  for (int i = 0; i < scene.materials_size(); ++i) {
    const auto& m = scene.materials(i);
    std::string p = fmt::format("materials[{}]", i);
    if (m.name().empty()) c.fail(p + ".name", "must not be empty");
    if (!names.insert(m.name()).second)
      c.fail(p + ".name", fmt::format("'{}' is defined twice", m.name()));
    validateMaterial(c, p, m);
  }
  for (int i = 0; i < scene.objects_size(); ++i) {
    const auto& o = scene.objects(i);
    std::string p = fmt::format("objects[{}]", i);
    if (!o.name().empty()) p += fmt::format(" ('{}')", o.name());
    switch (o.shape_case()) {
      case v1::Object::kMesh:
        if (o.mesh().path().empty()) c.fail(p + ".mesh.path", "must not be empty");
        break;
      case v1::Object::kSphere:
        c.vec(p + ".sphere.center", o.sphere().center());
        c.finite(p + ".sphere.radius", o.sphere().radius());
        if (!(o.sphere().radius() > 0))
          c.fail(p + ".sphere.radius", fmt::format("must be > 0 (got {})", o.sphere().radius()));
        break;
      case v1::Object::kQuad:
        c.vec(p + ".quad.corner", o.quad().corner());
        c.nonZero(p + ".quad.edge1", o.quad().edge1());
        c.nonZero(p + ".quad.edge2", o.quad().edge2());
        break;
      case v1::Object::kPolygon:
        if (o.polygon().vertices_size() < 3)
          c.fail(p + ".polygon.vertices", "needs at least 3 vertices");
        for (int j = 0; j < o.polygon().vertices_size(); ++j)
          c.vec(fmt::format("{}.polygon.vertices[{}]", p, j), o.polygon().vertices(j));
        break;
      default:
        c.fail(p, "has no shape (expected one of mesh, sphere, quad, polygon)");
    }
    c.transform(p + ".transform", o.transform());
    c.animation(p + ".animation", o.animation());
    if (!o.material().empty() && !names.count(o.material()))
      c.fail(p + ".material", fmt::format("names unknown material '{}'", o.material()));
    if (o.material().empty() && o.shape_case() != v1::Object::kMesh)
      c.fail(p + ".material", "is required for shapes other than OBJ meshes");
  }
  for (int i = 0; i < scene.lights_size(); ++i) {
    const auto& l = scene.lights(i);
    std::string p = fmt::format("lights[{}]", i);
    switch (l.shape_case()) {
      case v1::Light::kPoint:
        c.vec(p + ".point.position", l.point().position());
        c.color(p + ".point.intensity", l.point().intensity(), 0, 1e30);
        break;
      case v1::Light::kSpot:
        c.vec(p + ".spot.position", l.spot().position());
        c.nonZero(p + ".spot.direction", l.spot().direction());
        c.color(p + ".spot.intensity", l.spot().intensity(), 0, 1e30);
        if (!(l.spot().cone_degrees() > 0 && l.spot().cone_degrees() <= 180))
          c.fail(p + ".spot.cone_degrees", "must be in (0, 180]");
        if (l.spot().falloff_degrees() < 0) c.fail(p + ".spot.falloff_degrees", "must be >= 0");
        break;
      case v1::Light::kRect:
        c.vec(p + ".rect.corner", l.rect().corner());
        c.nonZero(p + ".rect.edge1", l.rect().edge1());
        c.nonZero(p + ".rect.edge2", l.rect().edge2());
        c.color(p + ".rect.radiance", l.rect().radiance(), 0, 1e30);
        break;
      case v1::Light::kDisk:
        c.vec(p + ".disk.center", l.disk().center());
        c.nonZero(p + ".disk.normal", l.disk().normal());
        if (!(l.disk().radius() > 0)) c.fail(p + ".disk.radius", "must be > 0");
        c.color(p + ".disk.radiance", l.disk().radiance(), 0, 1e30);
        break;
      case v1::Light::kSphere:
        c.vec(p + ".sphere.center", l.sphere().center());
        if (!(l.sphere().radius() > 0)) c.fail(p + ".sphere.radius", "must be > 0");
        c.color(p + ".sphere.radiance", l.sphere().radiance(), 0, 1e30);
        break;
      default:
        c.fail(p, "has no shape (expected one of point, spot, rect, disk, sphere)");
    }
    if (l.zones() > 4096) c.fail(p + ".zones", "must be <= 4096");
  }
  const auto& r = scene.render();
  if (r.has_samples_per_pixel() && (r.samples_per_pixel() < 1 || r.samples_per_pixel() > 1 << 20))
    c.fail("render.samples_per_pixel",
           fmt::format("must be in [1, 1048576] (got {})", r.samples_per_pixel()));
  if (r.has_pixel_grid() && (r.pixel_grid() < 1 || r.pixel_grid() > 64))
    c.fail("render.pixel_grid", "must be in [1, 64]");
  c.finite("render.adaptive_threshold", r.adaptive_threshold());
  if (r.adaptive_threshold() < 0) c.fail("render.adaptive_threshold", "must be >= 0");
  if (r.has_max_depth() && r.max_depth() > 1024) c.fail("render.max_depth", "must be <= 1024");
  if (r.has_tile_size() && (r.tile_size() < 1 || r.tile_size() > 65536))
    c.fail("render.tile_size", "must be in [1, 65536]");
  if (r.has_light_zones() && (r.light_zones() < 1 || r.light_zones() > 4096))
    c.fail("render.light_zones", "must be in [1, 4096]");
  static const std::set<std::string> kChannels = {"depth", "normal", "albedo", "samples",
                                                  "variance"};
  for (int i = 0; i < r.output().channels_size(); ++i)
    if (!kChannels.count(r.output().channels(i)))
      c.fail(fmt::format("render.output.channels[{}]", i),
             fmt::format("'{}' is not one of depth, normal, albedo, samples, variance",
                         r.output().channels(i)));
  const auto& t = scene.timeline();
  if (t.has_fps() && !(t.fps() > 0 && std::isfinite(t.fps())))
    c.fail("timeline.fps", "must be > 0");
  if (t.frame_end() != 0 && t.frame_end() < t.frame_start())
    c.fail("timeline.frame_end", "must be >= timeline.frame_start");
  c.finite("timeline.shutter_open", t.shutter_open());
  c.finite("timeline.shutter_close", t.shutter_close());
  if (t.shutter_close() < t.shutter_open())
    c.fail("timeline.shutter_close", "must be >= timeline.shutter_open");
  c.color("environment.color", scene.environment().color(), 0, 1e30);
}

EffectiveSettings effectiveSettings(const v1::Scene& scene) {
  const auto& r = scene.render();
  EffectiveSettings s;
  if (r.has_samples_per_pixel()) s.samplesPerPixel = r.samples_per_pixel();
  if (r.has_pixel_grid()) s.pixelGrid = r.pixel_grid();
  s.adaptiveThreshold = r.adaptive_threshold();
  s.adaptiveMaxSamples =
      r.adaptive_max_samples() ? r.adaptive_max_samples() : 4 * s.samplesPerPixel;
  if (s.adaptiveMaxSamples < s.samplesPerPixel) s.adaptiveMaxSamples = s.samplesPerPixel;
  if (r.has_max_depth()) s.maxDepth = r.max_depth();
  s.seed = r.seed();
  if (r.has_tile_size()) s.tileSize = r.tile_size();
  if (r.has_light_zones()) s.lightZones = r.light_zones();
  return s;
}

}  // namespace tessera
