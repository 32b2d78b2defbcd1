// emitter.cpp — GLSL source, uniform values and vertex layouts per object.
// The lighting code mirrors shading/lighting.h (evaluateLighting) statement
// for statement: the same order of terms, the same zero-vector rules
// (safeNormalize), the same feature specialization (LightingFeatures from
// prepareLighting), unrolled per light with each light's kind known.
#include "glsl/emitter.h"

#include "glsl/geometry_export.h"

#include <array>
#include <stdexcept>
#include <string>

#include <glm/gtc/type_ptr.hpp>
#include <nlohmann/json.hpp>

#include "shading/draw_transforms.h"
#include "shading/normals.h"

namespace tessera::glsl {

namespace {

using shading::LightingFeatures;
using shading::PreparedLighting;
using shading::ShadingPath;

enum class Dialect { Gl330, Vulkan450 };

void addUniform(std::vector<Uniform>& uniforms, std::string name, std::string type, int arrayLength,
                std::vector<float> values) {
  uniforms.push_back({std::move(name), std::move(type), arrayLength, std::move(values)});
}

template <class Get>
std::vector<float> perLight(std::size_t count, Get get) {
  std::vector<float> values;
  for (std::size_t i = 0; i < count; ++i) {
    const glm::vec3 v = get(i);
    values.insert(values.end(), {v.x, v.y, v.z});
  }
  return values;
}

template <class Get>
std::vector<float> perLightScalar(std::size_t count, Get get) {
  std::vector<float> values;
  for (std::size_t i = 0; i < count; ++i) values.push_back(get(i));
  return values;
}

void addMaterialUniforms(std::vector<Uniform>& uniforms, const std::string& prefix, const shading::MaterialTerms& m,
                         const LightingFeatures& features) {
  const int n = int(m.diffuseProducts.size());
  addUniform(uniforms, prefix + "Constant", "vec3", 0, {m.constant.x, m.constant.y, m.constant.z});
  addUniform(uniforms, prefix + "Alpha", "float", 0, {m.alpha});
  if (n > 0) {
    addUniform(uniforms, prefix + "DiffuseProduct", "vec3", n, perLight(n, [&](std::size_t i) { return m.diffuseProducts[i]; }));
  }
  if (features.hasSpecular) {
    addUniform(uniforms, prefix + "Shininess", "float", 0, {m.shininess});
    if (n > 0) {
      addUniform(uniforms, prefix + "SpecularProduct", "vec3", n,
                 perLight(n, [&](std::size_t i) { return m.specularProducts[i]; }));
    }
  }
}

std::string floatLiteral(float value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.9g", double(value));
  std::string s = buffer;
  if (s.find_first_of(".e") == std::string::npos) s += ".0";
  return s;
}

// --- GLSL source ----------------------------------------------------------

std::string header(Dialect dialect) {
  return dialect == Dialect::Gl330 ? "#version 330 core\n" : "#version 450\n";
}

std::string uniformDeclarations(Dialect dialect, const std::vector<Uniform>& uniforms) {
  std::string s;
  auto declaration = [](const Uniform& u) {
    return u.type + " " + u.name + (u.arrayLength > 0 ? "[" + std::to_string(u.arrayLength) + "]" : "") + ";";
  };
  if (dialect == Dialect::Gl330) {
    for (const Uniform& u : uniforms) s += "uniform " + declaration(u) + "\n";
  } else {
    // One block shared by both stages (std140 offsets in the JSON).
    s += "layout(std140, set = 0, binding = 0) uniform TesseraDraw {\n";
    for (const Uniform& u : uniforms) s += "  " + declaration(u) + "\n";
    s += "};\n";
  }
  return s;
}

// `location` is ignored for GLSL 330, whose varyings match by name.
std::string varying(Dialect dialect, const char* direction, int location, bool flat, const char* type,
                    const char* name) {
  std::string s;
  if (dialect == Dialect::Vulkan450) s += "layout(location = " + std::to_string(location) + ") ";
  if (flat) s += "flat ";
  return s + direction + " " + type + " " + name + ";\n";
}

constexpr const char* kHelpers =
    "// normalize(a), except that the zero vector stays zero (shading/lane_math.h\n"
    "// safeNormalize): a point at the eye, a light on the surface, l = -v.\n"
    "vec3 safeNormalize(vec3 a) {\n"
    "  float lengthSquared = dot(a, a);\n"
    "  return a * (lengthSquared > 0.0 ? 1.0 / sqrt(lengthSquared) : 0.0);\n"
    "}\n";

constexpr const char* kPowHelper =
    "// x^e for x >= 0 with std::pow's values where GLSL's pow is undefined\n"
    "// (x = 0): 0^0 = 1, 0^e = 0 for e > 0 (raster/lane_exp_log.h powLane).\n"
    "float powStd(float x, float e) {\n"
    "  return e == 0.0 ? 1.0 : (x > 0.0 ? pow(x, e) : 0.0);\n"
    "}\n";

// The lighting equation of shading/lighting.h for material `prefix`,
// specialized: one block per light, its kind (positional or directional,
// with or without a cone) known, absent terms not emitted.
std::string lightingFunction(const std::string& function, const std::string& prefix, const PreparedLighting& lighting) {
  const LightingFeatures& f = lighting.features;
  std::string s;
  s += "// I = emission + globalAmbient*k_a + sum_i k_a*L_ia            (" + prefix + "Constant)\n";
  s += "//     + sum_i f(d_i) spot_i (k_d L_id max(l.n, 0)";
  if (f.hasSpecular) {
    s += lighting.specularModel == shading::SpecularModel::Blinn ? " + k_s L_is max(n.h, 0)^alpha" : " + k_s L_is max(r.v, 0)^alpha";
  }
  s += ")\n";
  s += "// Eye space, viewer at the origin; per-light ambient not attenuated (the lecture).\n";
  s += "vec4 " + function + "(vec3 posEye, vec3 n) {\n";
  if (f.hasSpecular) s += "  vec3 v = safeNormalize(-posEye);\n";
  s += "  vec3 color = " + prefix + "Constant;\n";
  for (std::size_t i = 0; i < lighting.lights.size(); ++i) {
    const shading::EyeLight& light = lighting.lights[i];
    const std::string k = "[" + std::to_string(i) + "]";
    const bool attenuated = f.hasAttenuation && light.positional;
    const bool spot = f.hasSpot && light.hasSpot;
    s += "  {  // light " + std::to_string(i) + ": " + (light.positional ? "positional" : "directional") +
         (spot ? ", spot" : "") + (attenuated ? ", attenuated" : "") + "\n";
    if (light.positional) {
      s += "    vec3 toLight = lightPosition" + k + " - posEye;\n";
      s += "    float dSquared = dot(toLight, toLight);\n";
      s += "    float d = sqrt(dSquared);\n";
      s += "    vec3 l = toLight * (d > 0.0 ? 1.0 / d : 0.0);\n";
    } else {
      s += "    vec3 l = lightPosition" + k + ";  // unit direction towards the light\n";
    }
    const bool hasFactor = attenuated || spot;
    if (attenuated) {
      s += "    float attenuation = 1.0 / max(lightAttenuation" + k + ".x + lightAttenuation" + k +
           ".y * d + lightAttenuation" + k + ".z * dSquared, " + floatLiteral(shading::kMinAttenuationDenominator) +
           ");\n";
    } else if (spot) {
      s += "    float attenuation = 1.0;\n";
    }
    if (spot) {
      s += "    float cosTheta = -dot(l, spotAxis" + k + ");\n";
      s += "    attenuation = attenuation * (cosTheta >= spotCosCutoff" + k + " ? powStd(max(cosTheta, 0.0), spotExponent" + k +
           ") : 0.0);\n";
    }
    s += "    float lDotN = dot(l, n);\n";
    s += "    vec3 term = " + prefix + "DiffuseProduct" + k + " * max(lDotN, 0.0);\n";
    if (f.hasSpecular) {
      if (lighting.specularModel == shading::SpecularModel::Phong) {
        s += "    float cosine = dot((2.0 * lDotN) * n - l, v);  // r.v, r = 2(l.n)n - l\n";
      } else {
        s += "    float cosine = dot(n, safeNormalize(l + v));  // n.h\n";
      }
      s += "    term = term + " + prefix + "SpecularProduct" + k + " * (lDotN > 0.0 ? powStd(max(cosine, 0.0), " + prefix +
           "Shininess) : 0.0);\n";
    }
    s += hasFactor ? "    color = color + attenuation * term;\n" : "    color = color + term;\n";
    s += "  }\n";
  }
  s += "  return vec4(color, " + prefix + "Alpha);\n";
  s += "}\n";
  return s;
}

bool needsPow(const PreparedLighting& lighting) {
  if (lighting.features.hasSpecular && !lighting.lights.empty()) return true;
  if (!lighting.features.hasSpot) return false;
  for (const shading::EyeLight& light : lighting.lights) {
    if (light.hasSpot) return true;
  }
  return false;
}

std::string lightingFunctions(const PreparedLighting& lighting) {
  std::string s = kHelpers;
  if (needsPow(lighting)) s += kPowHelper;
  s += lightingFunction("lightFront", "front", lighting);
  if (lighting.back) s += lightingFunction("lightBack", "back", lighting);
  return s;
}

std::string vertexShader(Dialect dialect, const GlslProgram& program, const PreparedLighting& lighting) {
  const bool twoSided = program.twoSided;
  std::string s = header(dialect);
  s += "// Tessera " + std::string(shading::shadingPathName(program.path)) + " path, object " + std::to_string(program.object) + " (" +
       program.objectName + "): vertex stage.\n";
  for (const VertexAttribute& a : program.layout.attributes) {
    s += "layout(location = " + std::to_string(a.location) + ") in vec3 " + a.name + ";\n";
  }
  s += uniformDeclarations(dialect, program.uniforms);
  const bool colorPath = program.path != ShadingPath::Phong;
  const bool flat = program.path == ShadingPath::FlatConstant;
  if (colorPath) {
    s += varying(dialect, "out", 0, flat, "vec4", "colorFront");
    if (twoSided) s += varying(dialect, "out", 1, flat, "vec4", "colorBack");
    s += lightingFunctions(lighting);
  } else {
    s += varying(dialect, "out", 0, false, "vec3", "posEye");
    s += varying(dialect, "out", 1, false, "vec3", "normalEye");
    s += kHelpers;
  }
  s += "void main() {\n";
  s += "  gl_Position = clipFromModel * vec4(position, 1.0);\n";
  switch (program.path) {
    case ShadingPath::Phong:
      s += "  // DEVIATION (lecture, \"Lighting in the Fragment Shader\"): eye-space position and\n"
           "  // normal (normal matrix), not projection * model_view; normalized per vertex.\n";
      s += "  posEye = vec3(eyeFromModel * vec4(position, 1.0));\n";
      s += "  normalEye = safeNormalize(normalMatrix * normal);\n";
      break;
    case ShadingPath::Gouraud:
      s += "  // DEVIATION (lecture, \"Lighting in the vertex shader\"): lit in eye space with the\n"
           "  // normal matrix; the projection is used for gl_Position only.\n";
      s += "  vec3 p = vec3(eyeFromModel * vec4(position, 1.0));\n";
      s += "  vec3 n = safeNormalize(normalMatrix * normal);\n";
      break;
    case ShadingPath::Flat:
      s += "  // The lecture's application-side flat lighting: each vertex of the expanded\n"
           "  // mesh carries its face's normal; lit at the vertex, colours interpolated.\n";
      s += "  vec3 p = vec3(eyeFromModel * vec4(position, 1.0));\n";
      s += "  vec3 n = safeNormalize(normalMatrix * faceNormal);\n";
      break;
    case ShadingPath::FlatConstant:
      s += "  // One colour per face: lit at the face's centroid with its face normal (both\n"
           "  // per-face attributes of the expanded mesh); a flat varying.\n";
      s += "  vec3 p = vec3(eyeFromModel * vec4(faceCentroid, 1.0));\n";
      s += "  vec3 n = safeNormalize(normalMatrix * faceNormal);\n";
      break;
  }
  if (colorPath) {
    s += "  colorFront = lightFront(p, n);\n";
    if (twoSided) s += "  colorBack = lightBack(p, -n);  // two-sided: back material, flipped normal\n";
  }
  s += "}\n";
  return s;
}

std::string fragmentShader(Dialect dialect, const GlslProgram& program, const PreparedLighting& lighting) {
  const bool twoSided = program.twoSided;
  std::string s = header(dialect);
  s += "// Tessera " + std::string(shading::shadingPathName(program.path)) + " path, object " + std::to_string(program.object) + " (" +
       program.objectName + "): fragment stage.\n";
  s += "// Outputs: linear RGBA, unclamped (clamped by the framebuffer write, as Tessera's);\n"
       "// the primitive ID as tessera render --primitive-ids counts it.\n";
  s += uniformDeclarations(dialect, program.uniforms);
  const bool flat = program.path == ShadingPath::FlatConstant;
  if (program.path == ShadingPath::Phong) {
    s += varying(dialect, "in", 0, false, "vec3", "posEye");
    s += varying(dialect, "in", 1, false, "vec3", "normalEye");
  } else {
    s += varying(dialect, "in", 0, flat, "vec4", "colorFront");
    if (twoSided) s += varying(dialect, "in", 1, flat, "vec4", "colorBack");
  }
  s += "layout(location = 0) out vec4 fragColor;\n";
  s += "layout(location = 1) out uint primitiveId;\n";
  if (program.path == ShadingPath::Phong) s += lightingFunctions(lighting);
  s += "void main() {\n";
  if (program.path == ShadingPath::Phong) {
    s += "  vec3 n = safeNormalize(normalEye);  // the lecture's NN = normalize(N)\n";
    if (twoSided) {
      s += "  fragColor = gl_FrontFacing ? lightFront(posEye, n) : lightBack(posEye, -n);\n";
    } else {
      s += "  fragColor = lightFront(posEye, n);  // one-sided: front material on both sides\n";
    }
  } else {
    s += twoSided ? "  fragColor = gl_FrontFacing ? colorFront : colorBack;\n" : "  fragColor = colorFront;\n";
  }
  s += "  primitiveId = firstPrimitiveId + uint(gl_PrimitiveID);\n";
  s += "}\n";
  return s;
}

std::vector<float> matrixValues(const glm::mat4& m) {
  const float* p = glm::value_ptr(m);
  return std::vector<float>(p, p + 16);
}
std::vector<float> matrixValues(const glm::mat3& m) {
  const float* p = glm::value_ptr(m);
  return std::vector<float>(p, p + 9);
}

}  // namespace

std::string programStem(const GlslProgram& program) { return "object" + std::to_string(program.object); }

GlslProgram emitProgram(const scenes::Scene& scene, std::size_t objectIndex, std::uint32_t firstPrimitiveId) {
  const scenes::SceneObject& object = scene.objects.at(objectIndex);
  // The per-draw values exactly as shading::drawLitMesh computes them.
  shading::DrawTransforms transforms;
  transforms.eyeFromModel = scene.camera.eyeFromWorld * object.worldFromModel;
  transforms.clipFromModel = scene.camera.clipFromEye * transforms.eyeFromModel;
  transforms.normalMatrix = shading::normalMatrix(transforms.eyeFromModel);
  const PreparedLighting lighting =
      shading::prepareLighting(scene.lighting, scene.camera.eyeFromWorld, object.surface.front, object.surface.back);

  GlslProgram program;
  program.object = objectIndex;
  program.objectName = object.name;
  program.path = object.surface.path;
  program.twoSided = lighting.back.has_value();
  program.features = lighting.features;
  program.firstPrimitiveId = firstPrimitiveId;

  VertexLayout& layout = program.layout;
  switch (program.path) {
    case ShadingPath::Gouraud:
    case ShadingPath::Phong:
      layout = {true, 6, {{"position", 0, 3, 0}, {"normal", 1, 3, 3}}};
      break;
    case ShadingPath::Flat:
      layout = {false, 6, {{"position", 0, 3, 0}, {"faceNormal", 1, 3, 3}}};
      break;
    case ShadingPath::FlatConstant:
      layout = {false, 9, {{"position", 0, 3, 0}, {"faceNormal", 1, 3, 3}, {"faceCentroid", 2, 3, 6}}};
      break;
  }

  std::vector<Uniform>& u = program.uniforms;
  addUniform(u, "clipFromModel", "mat4", 0, matrixValues(transforms.clipFromModel));
  addUniform(u, "eyeFromModel", "mat4", 0, matrixValues(transforms.eyeFromModel));
  addUniform(u, "normalMatrix", "mat3", 0, matrixValues(transforms.normalMatrix));
  const std::size_t n = lighting.lights.size();
  const auto& lights = lighting.lights;
  if (n > 0) {
    addUniform(u, "lightPosition", "vec3", int(n), perLight(n, [&](std::size_t i) { return lights[i].position; }));
    if (lighting.features.hasAttenuation) {
      addUniform(u, "lightAttenuation", "vec3", int(n), perLight(n, [&](std::size_t i) { return lights[i].attenuation; }));
    }
    if (lighting.features.hasSpot) {
      addUniform(u, "spotAxis", "vec3", int(n), perLight(n, [&](std::size_t i) { return lights[i].spotAxis; }));
      addUniform(u, "spotCosCutoff", "float", int(n), perLightScalar(n, [&](std::size_t i) { return lights[i].spotCosCutoff; }));
      addUniform(u, "spotExponent", "float", int(n), perLightScalar(n, [&](std::size_t i) { return lights[i].spotExponent; }));
    }
  }
  addMaterialUniforms(u, "front", lighting.front, lighting.features);
  if (lighting.back) addMaterialUniforms(u, "back", *lighting.back, lighting.features);
  addUniform(u, "firstPrimitiveId", "uint", 0, {float(firstPrimitiveId)});

  program.vertex330 = vertexShader(Dialect::Gl330, program, lighting);
  program.fragment330 = fragmentShader(Dialect::Gl330, program, lighting);
  program.vertex450 = vertexShader(Dialect::Vulkan450, program, lighting);
  program.fragment450 = fragmentShader(Dialect::Vulkan450, program, lighting);
  return program;
}

std::vector<GlslProgram> emitScene(const scenes::Scene& scene) {
  std::vector<GlslProgram> programs;
  std::uint32_t firstPrimitiveId = 0;
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    programs.push_back(emitProgram(scene, i, firstPrimitiveId));
    firstPrimitiveId += std::uint32_t(scene.objects[i].mesh.indices.size() / 3);
  }
  return programs;
}

}  // namespace tessera::glsl
