// parse_lights_materials.cpp — a scene file's shading paths, specular
// models, lights and materials; see FORMAT.md.
// Inputs: the "shading", "specular_model", "shininess_model" fields, one
// element of "lights", one entry of "materials" -> the shading enums,
// shading::Light, shading::Material, or an InputError naming the field.
// Does not: convert shininess between models or count the lights
// (scene_file.cpp does both).
#include "scenes/scene_parse.h"

#include <string>

#include "shading/light.h"

namespace tessera::scenes::detail {

shading::ShadingPath parseShadingPath(const Field& f) {
  using shading::ShadingPath;
  return f.choice<ShadingPath>({{"flat", ShadingPath::Flat},
                                {"flat_constant", ShadingPath::FlatConstant},
                                {"gouraud", ShadingPath::Gouraud},
                                {"phong", ShadingPath::Phong}});
}

shading::SpecularModel parseSpecularModel(const Field& f) {
  using shading::SpecularModel;
  return f.choice<SpecularModel>({{"phong", SpecularModel::Phong}, {"blinn", SpecularModel::Blinn}});
}

shading::Light parseLight(const Field& f) {
  f.expectObject({"position", "ambient", "diffuse", "specular", "attenuation", "frame", "spot"});
  shading::Light light;
  if (auto p = f.find("position")) {
    const auto v = p->numbers(4);
    light.position = {v[0], v[1], v[2], v[3]};
    if (const char* problem = shading::lightPositionProblem(light.position)) p->fail(problem);
  }
  if (auto a = f.find("ambient")) light.ambient = a->colour();
  if (auto d = f.find("diffuse")) light.diffuse = d->colour();
  if (auto s = f.find("specular")) light.specular = s->colour();
  if (auto at = f.find("attenuation")) {
    const auto v = at->numbers(3);
    for (int i = 0; i < 3; ++i) {
      if (v[i] < 0.0f) at->at(i).fail("attenuation coefficients must be >= 0");
    }
    if (v[0] == 0.0f && v[1] == 0.0f && v[2] == 0.0f) at->fail("attenuation must not be all zero (1 / 0)");
    light.attenuation = {v[0], v[1], v[2]};
  }
  if (auto fr = f.find("frame")) {
    light.frame = fr->choice<shading::LightFrame>({{"camera", shading::LightFrame::Camera},
                                                   {"world", shading::LightFrame::World}});
  }
  if (auto s = f.find("spot")) {
    s->expectObject({"direction", "cutoff", "exponent"});
    if (light.position.w != 1.0f) s->fail("a spotlight needs a positional light (position w = 1)");
    shading::Spot spot;
    if (auto d = s->find("direction")) spot.direction = d->nonZeroVec3();
    if (auto c = s->find("cutoff")) {
      spot.cutoffDegrees = c->numberFloat();
      // OpenGL's GL_SPOT_CUTOFF range: [0, 90], or exactly 180 for no cone.
      if (!((spot.cutoffDegrees >= 0.0f && spot.cutoffDegrees <= 90.0f) || spot.cutoffDegrees == 180.0f)) {
        c->fail("cutoff must be in [0, 90] degrees, or 180 (no cone)");
      }
    }
    if (auto e = s->find("exponent")) spot.exponent = e->numberAtLeast(0.0);
    light.spot = spot;
  }
  return light;
}

shading::Material parseMaterial(const Field& f) {
  f.expectObject({"ambient", "diffuse", "specular", "emission", "shininess"});
  shading::Material m;
  if (auto a = f.find("ambient")) m.ambient = a->colour();
  if (auto d = f.find("diffuse")) m.diffuse = d->colour();
  if (auto s = f.find("specular")) m.specular = s->colour();
  if (auto e = f.find("emission")) m.emission = e->colour();
  if (auto s = f.find("shininess")) m.shininess = s->numberAtLeast(0.0);
  return m;
}

}  // namespace tessera::scenes::detail
