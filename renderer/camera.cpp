#include "renderer/camera.h"

#include "renderer/util/sampling.h"

namespace tessera {
namespace {
Imath::V3d toV3d(const v1::Vec3& v) {
  return Imath::V3d(v.x(), v.y(), v.z());
}
}  // namespace

Camera::Camera(const v1::Camera& camera, double shutterOpen, double shutterClose)
    : proto_(camera),
      width_(static_cast<int>(camera.width())),
      height_(static_cast<int>(camera.height())),
      shutterOpen_(shutterOpen),
      shutterClose_(shutterClose) {
  tanHalfFov_ = static_cast<float>(std::tan(0.5 * camera.fov_degrees() * M_PI / 180.0));
  aspect_ = static_cast<double>(width_) / height_;
  twoOverWidth_ = 2.0 / width_;
  twoOverHeight_ = 2.0 / height_;
  const auto& lens = camera.lens();
  if (lens.has_f_number())
    lensRadius_ = static_cast<float>(lens.focal_length() / (2.0 * lens.f_number()));
  else if (lens.has_aperture_radius())
    lensRadius_ = static_cast<float>(lens.aperture_radius());
  if (lens.focus_distance() > 0) focusDistance_ = static_cast<float>(lens.focus_distance());
  staticPose_ = poseAt(shutterOpen);
  if (camera.keys_size() >= 2 && shutterClose > shutterOpen) {
    Pose a = poseAt(shutterOpen), b = poseAt(shutterClose);
    moves_ = a.position != b.position || a.forward != b.forward || a.up != b.up;
    for (const auto& k : camera.keys())
      if (k.time() > shutterOpen && k.time() < shutterClose) moves_ = true;
  }
}

Camera::Pose Camera::poseAt(double time) const {
  Imath::V3d pos, at, up(0, 1, 0);
  if (proto_.keys_size() >= 1) {
    const auto& keys = proto_.keys();
    int i = 0;
    while (i + 1 < keys.size() && keys[i + 1].time() < time) ++i;
    const auto& k0 = keys[i];
    const auto& k1 = keys[std::min(i + 1, keys.size() - 1)];
    double a = 0;
    if (k1.time() > k0.time())
      a = std::clamp((time - k0.time()) / (k1.time() - k0.time()), 0.0, 1.0);
    if (time <= keys[0].time()) a = 0;
    pos = (1 - a) * toV3d(k0.position()) + a * toV3d(k1.position());
    at = (1 - a) * toV3d(k0.look_at()) + a * toV3d(k1.look_at());
    Imath::V3d u0 = k0.has_up() ? toV3d(k0.up()) : Imath::V3d(0, 1, 0);
    Imath::V3d u1 = k1.has_up() ? toV3d(k1.up()) : Imath::V3d(0, 1, 0);
    if (u0.length() == 0) u0 = Imath::V3d(0, 1, 0);
    if (u1.length() == 0) u1 = Imath::V3d(0, 1, 0);
    up = (1 - a) * u0 + a * u1;
  } else {
    pos = toV3d(proto_.position());
    at = toV3d(proto_.look_at());
    if (proto_.has_up()) up = toV3d(proto_.up());
  }
  Pose p;
  p.position = pos;
  p.forward = (at - pos).normalized();
  Imath::V3d right = p.forward.cross(up);
  if (right.length() < 1e-12) {
    // up parallel to the view: pick any perpendicular so the camera still works.
    right =
        p.forward.cross(std::fabs(p.forward.y) < 0.9 ? Imath::V3d(0, 1, 0) : Imath::V3d(1, 0, 0));
  }
  p.right = right.normalized();
  p.up = p.right.cross(p.forward);
  return p;
}

Ray Camera::generateRay(float filmX, float filmY, Vec2 lensSample, float timeSample) const {
  Ray ray;
  Pose movingPose;
  const Pose* posePtr = &staticPose_;  // a moving camera's pose is computed, a static one read
  if (shutterClose_ > shutterOpen_) {
    ray.time = timeSample;
    if (moves_) {
      movingPose = poseAt(shutterOpen_ + timeSample * (shutterClose_ - shutterOpen_));
      posePtr = &movingPose;
    }
  }
  const Pose& pose = *posePtr;
  // Products with per-frame reciprocals instead of divisions: in double, the difference is at
  // most an ulp of a double, far below the float the direction is rounded to.
  double sx = (filmX * twoOverWidth_ - 1.0) * tanHalfFov_ * aspect_;
  double sy = (1.0 - filmY * twoOverHeight_) * tanHalfFov_;
  Imath::V3d dir = pose.forward + sx * pose.right + sy * pose.up;  // z = 1 along forward
  Imath::V3d origin = pose.position;
  if (lensRadius_ > 0) {
    // Thin lens: every ray through the lens meets the pinhole ray on the plane of focus.
    Vec2 d = sampleUnitDiskConcentric(lensSample) * lensRadius_;
    Imath::V3d focusPoint = origin + dir * static_cast<double>(focusDistance_);
    origin = origin + pose.right * static_cast<double>(d.x) + pose.up * static_cast<double>(d.y);
    dir = focusPoint - origin;
  }
  // One division instead of Imath's three: the length is at least the focus distance times
  // the unit forward component, so its reciprocal cannot overflow.
  dir *= 1.0 / std::sqrt(dir.length2());
  ray.origin = Vec3(static_cast<float>(origin.x), static_cast<float>(origin.y),
                    static_cast<float>(origin.z));
  ray.direction =
      Vec3(static_cast<float>(dir.x), static_cast<float>(dir.y), static_cast<float>(dir.z));
  return ray;
}

textures::RayDifferential Camera::rayDifferential(float filmX, float filmY,
                                                  float timeSample) const {
  double absTime = shutterOpen_;
  if (shutterClose_ > shutterOpen_)
    absTime = shutterOpen_ + timeSample * (shutterClose_ - shutterOpen_);
  Pose pose = moves_ ? poseAt(absTime) : staticPose_;
  const double aspect = aspect_;
  double sx = (filmX * twoOverWidth_ - 1.0) * tanHalfFov_ * aspect;
  double sy = (1.0 - filmY * twoOverHeight_) * tanHalfFov_;
  Imath::V3d dir = pose.forward + sx * pose.right + sy * pose.up;
  // One pixel to the right moves sx by 2 tan(fov/2) aspect / width; one down lowers sy.
  Imath::V3d dDdx = pose.right * (2.0 * tanHalfFov_ * aspect / width_);
  Imath::V3d dDdy = pose.up * (-2.0 * tanHalfFov_ / height_);
  auto toF = [](const Imath::V3d& v) {
    return Vec3(static_cast<float>(v.x), static_cast<float>(v.y), static_cast<float>(v.z));
  };
  textures::RayDifferential d;
  d.dDdx = textures::unitDirectionDifferential(toF(dir), toF(dDdx));
  d.dDdy = textures::unitDirectionDifferential(toF(dir), toF(dDdy));
  return d;
}

}  // namespace tessera
