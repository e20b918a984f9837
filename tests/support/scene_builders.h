#pragma once
// Small scenes built in code for the renderer's tests.
#include "tessera/v1/scene.pb.h"

namespace tessera::testing {

inline v1::Vec3 vec(double x, double y, double z) {
  v1::Vec3 v;
  v.set_x(x);
  v.set_y(y);
  v.set_z(z);
  return v;
}
inline v1::Rgb rgb(double r, double g, double b) {
  v1::Rgb c;
  c.set_r(r);
  c.set_g(g);
  c.set_b(b);
  return c;
}

inline v1::Material* addDiffuse(v1::Scene& s, const std::string& name, double rho) {
  auto* m = s.add_materials();
  m->set_name(name);
  *m->mutable_diffuse() = rgb(rho, rho, rho);
  return m;
}

inline void setCamera(v1::Scene& s, v1::Vec3 pos, v1::Vec3 at, int w, int h, double fov) {
  auto* c = s.mutable_camera();
  *c->mutable_position() = pos;
  *c->mutable_look_at() = at;
  *c->mutable_up() = vec(0, 1, 0);
  c->set_width(w);
  c->set_height(h);
  c->set_fov_degrees(fov);
}

inline v1::Object* addQuad(v1::Scene& s, const std::string& material, v1::Vec3 corner, v1::Vec3 e1,
                           v1::Vec3 e2) {
  auto* o = s.add_objects();
  o->set_name("quad");
  o->set_material(material);
  *o->mutable_quad()->mutable_corner() = corner;
  *o->mutable_quad()->mutable_edge1() = e1;
  *o->mutable_quad()->mutable_edge2() = e2;
  return o;
}

inline v1::Object* addSphere(v1::Scene& s, const std::string& material, v1::Vec3 c, double r) {
  auto* o = s.add_objects();
  o->set_name("sphere");
  o->set_material(material);
  *o->mutable_sphere()->mutable_center() = c;
  o->mutable_sphere()->set_radius(r);
  return o;
}

}  // namespace tessera::testing
