#pragma once
// Scene transforms: the proto Transform as a matrix, and keyframed animation sampled in time.
#include <Imath/ImathMatrix.h>

#include "tessera/v1/scene.pb.h"

namespace tessera {

// Imath matrices act on row vectors (p' = p * M), so "translate * rotate * scale" applied to a
// point reads scale first: M = S * R * T in Imath's order.
Imath::M44d toMatrix(const v1::Transform& t);

// The object-to-world matrix at `time`: keyframes interpolate translation and scale linearly
// and rotation by slerp; no animation means the static transform.
Imath::M44d transformAt(const v1::Object& object, double time);

// True when the object's transform changes anywhere inside [t0, t1].
bool movesDuring(const v1::Object& object, double t0, double t1);

}  // namespace tessera
