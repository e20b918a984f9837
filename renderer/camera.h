#pragma once
// A perspective camera with an optional thin lens (depth of field) and keyframed motion.
// Right-handed look-at as gluLookAt: forward = look_at - position, right = forward x up.
#include "renderer/textures/ray_differentials.h"
#include "renderer/util/math.h"
#include "tessera/v1/scene.pb.h"

namespace tessera {

struct Ray {
  Vec3 origin;
  Vec3 direction;  // unit length
  float time = 0;  // in [0, 1] over the frame's shutter (Embree's ray time)
};

class Camera {
 public:
  // `shutterOpen`/`shutterClose` are absolute times (seconds) of this frame's shutter.
  Camera(const v1::Camera& camera, double shutterOpen, double shutterClose);

  // A ray through film position (x, y) in pixels (continuous, y down), lens sample in [0,1)^2,
  // time sample in [0, 1).
  Ray generateRay(float filmX, float filmY, Vec2 lensSample, float timeSample) const;
  // How the pinhole ray through (filmX, filmY) changes per pixel step in x and y (Igehy's ray
  // differentials), the source of texture footprints. A thin lens uses the same differentials:
  // the footprint of the pixel's cone of rays at the plane of focus.
  textures::RayDifferential rayDifferential(float filmX, float filmY, float timeSample) const;

  int width() const { return width_; }
  int height() const { return height_; }
  bool hasLens() const { return lensRadius_ > 0; }
  bool moves() const { return moves_; }
  float lensRadius() const { return lensRadius_; }
  float focusDistance() const { return focusDistance_; }
  // Pixels per unit of tan(angle) on the film, vertically (for footprint and blur estimates).
  float pixelsPerTan() const { return 0.5f * height_ / tanHalfFov_; }

 private:
  struct Pose {
    Imath::V3d position, forward, right, up;
  };
  Pose poseAt(double time) const;

  v1::Camera proto_;
  int width_, height_;
  double shutterOpen_, shutterClose_;
  float tanHalfFov_;
  float lensRadius_ = 0;
  float focusDistance_ = 1;
  bool moves_ = false;
  Pose staticPose_;
  // Per-frame constants of generateRay and rayDifferential.
  double aspect_ = 1;
  double twoOverWidth_ = 1, twoOverHeight_ = 1;
};

}  // namespace tessera
