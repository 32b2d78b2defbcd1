// scene_file.cpp — JSON scene file -> Scene; see scene_file.h and FORMAT.md.
//
// Every value is read through a Field: the JSON value plus its path, so
// each check can name what it rejects. Keys are checked against each
// object's allowed set first, so a typo is reported as an unknown key rather
// than silently becoming a default.
#include "scenes/scene_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <algorithm>
#include <new>
#include <initializer_list>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <nlohmann/json.hpp>

#include "scenes/input_file.h"
#include "scenes/mesh_loader.h"
#include "scenes/shapes.h"
#include "shading/normals.h"

namespace tessera::scenes {
namespace {

using nlohmann::json;

const char* typeName(const json& j) {
  if (j.is_number_integer()) return "an integer";
  if (j.is_number()) return "a number";
  if (j.is_string()) return "a string";
  if (j.is_boolean()) return "a boolean";
  if (j.is_array()) return "an array";
  if (j.is_object()) return "an object";
  return "null";
}

// The smallest normal float (FLT_MIN).
constexpr float kMinNormalFloat = 1.17549435e-38f;

// v scaled by the power of two that brings its largest component into
// [1, 2). Exact, unless a component drops below the normal range (then it
// is below 2^-126 of the largest and normalize would flush it anyway), so
// normalize(unitScale(v)) equals normalize(v) wherever the latter is
// finite (identical for every v already in [1, 2), such as (0, 1, 0)), and
// is finite also for a v whose squared length underflows (a denormal axis,
// 1e-45) or overflows (1e20) a float. v must be non-zero.
glm::vec3 unitScale(const glm::vec3& v) {
  const float largest = std::max({std::abs(v.x), std::abs(v.y), std::abs(v.z)});
  const int e = std::ilogb(largest);
  return {std::ldexp(v.x, -e), std::ldexp(v.y, -e), std::ldexp(v.z, -e)};
}

std::string formatNumber(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

// A JSON value and where it is.
class Field {
 public:
  Field(const std::string& file, const json& value, std::string path)
      : file_(&file), value_(&value), path_(std::move(path)) {}

  const json& value() const { return *value_; }
  const std::string& path() const { return path_; }

  [[noreturn]] void fail(const std::string& message) const { throw InputError(*file_, path_, message); }

  std::string childPath(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

  // The member `key`, or nothing when absent.
  std::optional<Field> find(const std::string& key) const {
    auto it = value_->find(key);
    if (it == value_->end()) return std::nullopt;
    return Field(*file_, *it, childPath(key));
  }
  Field require(const std::string& key) const {
    auto f = find(key);
    if (!f) throw InputError(*file_, childPath(key), "missing required key");
    return *f;
  }
  Field at(std::size_t i) const {
    return Field(*file_, (*value_)[i], path_ + "[" + std::to_string(i) + "]");
  }

  // An object whose keys are all in `allowed`.
  void expectObject(std::initializer_list<const char*> allowed) const {
    if (!value_->is_object()) fail(std::string("expected an object, got ") + typeName(*value_));
    for (auto it = value_->begin(); it != value_->end(); ++it) {
      bool known = false;
      for (const char* k : allowed) known = known || it.key() == k;
      if (!known) {
        std::string list;
        for (const char* k : allowed) list += (list.empty() ? "" : ", ") + std::string(k);
        throw InputError(*file_, childPath(it.key()), "unknown key '" + it.key() + "' (allowed here: " + list + ")");
      }
    }
  }
  void expectArray() const {
    if (!value_->is_array()) fail(std::string("expected an array, got ") + typeName(*value_));
  }

  double number() const {
    if (!value_->is_number()) fail(std::string("expected a number, got ") + typeName(*value_));
    const double v = value_->get<double>();
    // JSON has no NaN or Infinity literals; an overflowing literal (1e999) is how one gets here.
    if (!std::isfinite(v)) fail("number is not finite");
    return v;
  }
  float numberFloat() const {
    const double v = number();
    if (!std::isfinite(float(v))) fail("number " + formatNumber(v) + " overflows a float");
    return float(v);
  }
  float numberAtLeast(double lo) const {
    const float v = numberFloat();
    if (!(v >= lo)) fail("must be >= " + formatNumber(lo) + ", got " + formatNumber(v));
    return v;
  }
  float numberAbove(double lo) const {
    const float v = numberFloat();
    if (!(v > lo)) fail("must be > " + formatNumber(lo) + ", got " + formatNumber(v));
    return v;
  }
  int integer(int lo, int hi) const {
    if (!value_->is_number_integer()) fail(std::string("expected an integer, got ") + typeName(*value_));
    // Through double: every int is exact, and a huge unsigned value still compares as out of range.
    const double v = value_->get<double>();
    if (v < lo || v > hi) {
      fail("must be an integer in " + std::to_string(lo) + ".." + std::to_string(hi) + ", got " + value_->dump());
    }
    return int(v);
  }
  bool boolean() const {
    if (!value_->is_boolean()) fail(std::string("expected true or false, got ") + typeName(*value_));
    return value_->get<bool>();
  }
  std::string string() const {
    if (!value_->is_string()) fail(std::string("expected a string, got ") + typeName(*value_));
    return value_->get<std::string>();
  }
  template <class E>
  E choice(std::initializer_list<std::pair<const char*, E>> options) const {
    std::string list;
    for (const auto& [name, e] : options) list += (list.empty() ? "\"" : ", \"") + std::string(name) + "\"";
    if (!value_->is_string()) fail("expected one of " + list + ", got " + typeName(*value_));
    const std::string s = value_->get<std::string>();
    for (const auto& [name, e] : options) {
      if (s == name) return e;
    }
    fail("unknown value \"" + s + "\" (expected one of " + list + ")");
  }
  // An array of exactly n finite numbers.
  std::vector<float> numbers(std::size_t n) const { return numbers(n, n); }
  std::vector<float> numbers(std::size_t minCount, std::size_t maxCount) const {
    expectArray();
    const std::size_t size = value_->size();
    if (size < minCount || size > maxCount) {
      fail("expected " + std::to_string(minCount) + (minCount == maxCount ? "" : " or " + std::to_string(maxCount)) +
           " numbers, got " + std::to_string(size));
    }
    std::vector<float> out;
    for (std::size_t i = 0; i < size; ++i) out.push_back(at(i).numberFloat());
    return out;
  }
  glm::vec3 vec3() const {
    const auto v = numbers(3);
    return {v[0], v[1], v[2]};
  }
  glm::vec3 nonZeroVec3() const {
    const glm::vec3 v = vec3();
    if (v == glm::vec3(0.0f)) fail("must not be the zero vector (it gives a direction)");
    return v;
  }
  // [r, g, b] (alpha 1) or [r, g, b, a]; components >= 0 (no upper bound:
  // light intensities above 1 are meaningful), alpha in [0, 1].
  glm::vec4 colour() const {
    const auto v = numbers(3, 4);
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (v[i] < 0.0f) at(i).fail("colour component must be >= 0");
    }
    if (v.size() == 4 && v[3] > 1.0f) at(3).fail("alpha must be in [0, 1]");
    return {v[0], v[1], v[2], v.size() == 4 ? v[3] : 1.0f};
  }

 private:
  const std::string* file_;
  const json* value_;
  std::string path_;
};

// Builds the DOM through nlohmann's SAX interface (json::sax_parse) at a
// constant cost per event plus O(log k) per key of a k-key object, so
// parsing is linear in the file's size (up to that log). It replaces
// json::parse with a callback, whose parser rescans the parent container
// after every object it keeps (looking for discarded values): 1e5 lights
// took 3.2 s of CPU there, 1e4 named materials 0.5 s.
// While building it rejects, naming the field:
//  - duplicate keys (nlohmann would keep the last silently, hiding a
//    copy-paste slip), found in the object's own map as the key arrives;
//  - nesting deeper than kMaxJsonDepth, an array or object with more than
//    kMaxJsonMembers members, more than kMaxJsonValues values in all
//    (bounds on the DOM's memory, checked before it grows past them).
class DomBuilder {
 public:
  explicit DomBuilder(const std::string& file) : file_(file) {}

  json& root() { return root_; }

  // The json_sax interface (nlohmann/detail/input/json_sax.hpp).
  bool null() { return value(nullptr); }
  bool boolean(bool v) { return value(v); }
  bool number_integer(json::number_integer_t v) { return value(v); }
  bool number_unsigned(json::number_unsigned_t v) { return value(v); }
  bool number_float(json::number_float_t v, const json::string_t& /*text*/) { return value(v); }
  bool string(json::string_t& v) { return value(std::move(v)); }
  bool binary(json::binary_t& v) { return value(std::move(v)); }
  bool start_object(std::size_t /*unknown*/) { return open(json::value_t::object); }
  bool end_object() { return close(); }
  bool start_array(std::size_t /*unknown*/) { return open(json::value_t::array); }
  bool end_array() { return close(); }
  bool key(json::string_t& key) {
    Frame& top = frames_.back();
    countMember(top);
    top.key = key;
    auto [it, inserted] = top.node->get_ref<json::object_t&>().try_emplace(std::move(key));
    if (!inserted) fail("duplicate key '" + top.key + "'");
    pendingMember_ = &it->second;
    return true;
  }
  template <class Exception>
  bool parse_error(std::size_t /*byte*/, const std::string& /*token*/, const Exception& e) {
    // what() is "[json.exception.parse_error.101] parse error at line 3, column 5: ..."; drop the tag.
    std::string message = e.what();
    if (auto pos = message.find("] "); message.starts_with("[json.exception") && pos != std::string::npos) {
      message.erase(0, pos + 2);
    }
    // 406: a literal beyond double range (1e999), reported while its value
    // is the current one, so the path is the value's own.
    if (e.id == 406) fail("number is not finite: " + message);
    throw InputError(file_, "", "invalid JSON: " + message);
  }

  // Where the parser is: the last key of each open object, the index of
  // the current element of each open array; of the outermost `depth` only.
  std::string path(std::size_t depth = std::size_t(-1)) const {
    std::string p;
    for (std::size_t i = 0; i < frames_.size() && i < depth; ++i) {
      const Frame& f = frames_[i];
      if (f.isArray) {
        p += "[" + std::to_string(f.done) + "]";
      } else if (f.members > 0) {
        p += (p.empty() ? "" : ".") + f.key;
      }
    }
    return p;
  }

 private:
  struct Frame {
    json* node;
    bool isArray;
    std::size_t members = 0;  // members started so far, the current one included
    std::size_t done = 0;     // arrays: elements completed, so the current one's index
    std::string key;          // objects: the current member's key
  };

  [[noreturn]] void fail(const std::string& message) const { throw InputError(file_, path(), message); }

  void countMember(Frame& top) {
    if (++top.members > kMaxJsonMembers) {
      // Named by the container's path, not a member's beyond the limit.
      throw InputError(file_, path(frames_.size() - 1),
                       "more than " + std::to_string(kMaxJsonMembers) + " members (the limit for any array or object)");
    }
  }
  // A value is complete: the enclosing array moves on to its next index.
  void completed() {
    if (!frames_.empty() && frames_.back().isArray) ++frames_.back().done;
  }

  // The json value the next value goes into: the root, a new array element,
  // or the member whose key came last. Pointers into open containers stay
  // valid: a container only grows while none of its children is open.
  json* slot() {
    if (++values_ > kMaxJsonValues) {
      fail("more than " + std::to_string(kMaxJsonValues) + " JSON values in the file (the limit)");
    }
    if (frames_.empty()) return &root_;
    Frame& top = frames_.back();
    if (!top.isArray) return pendingMember_;
    countMember(top);
    json::array_t& array = top.node->get_ref<json::array_t&>();
    array.emplace_back();
    return &array.back();
  }

  template <class V>
  bool value(V&& v) {
    *slot() = json(std::forward<V>(v));
    completed();
    return true;
  }
  bool open(json::value_t type) {
    json* node = slot();
    if (frames_.size() >= kMaxJsonDepth) {
      fail("nested deeper than " + std::to_string(kMaxJsonDepth) + " arrays and objects (the limit)");
    }
    *node = json(type);
    frames_.push_back({node, type == json::value_t::array, 0, 0, {}});
    return true;
  }
  bool close() {
    frames_.pop_back();
    completed();
    return true;
  }

  const std::string& file_;
  json root_;
  std::vector<Frame> frames_;
  json* pendingMember_ = nullptr;
  std::size_t values_ = 0;
};

// Reads the whole scene file, bounded: the path is stat'ed before it is
// opened, so a FIFO, a device (/dev/zero) or a directory is refused without
// a read that could block or never end, and a file over kMaxSceneFileBytes
// without reading it. O_NONBLOCK: should the path become a FIFO between the
// stat and the open, open() returns at once instead of waiting for a writer
// (the fstat after it then refuses it). The read stops one byte past the
// limit, in case the file grows meanwhile.
std::string readSceneText(const std::filesystem::path& file, const std::string& fileName) {
  auto fail = [&](const std::string& message) { throw InputError(fileName, "", message); };
  if (std::string problem = inputFileProblem(file, kMaxSceneFileBytes); !problem.empty()) {
    fail("cannot read scene file: " + problem);
  }
  const int fd = ::open(file.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) fail(std::string("cannot open scene file: ") + std::strerror(errno));
  std::string text;
  try {
    struct stat st {};
    if (::fstat(fd, &st) != 0) fail(std::string("cannot read scene file: ") + std::strerror(errno));
    if (std::string problem = inputFileProblem(st, kMaxSceneFileBytes); !problem.empty()) {
      fail("cannot read scene file: " + problem);
    }
    text.resize(std::size_t(st.st_size) + 1);
    std::size_t done = 0;
    for (;;) {
      if (done == text.size()) {
        if (done > kMaxSceneFileBytes) {
          fail("scene file grew past the limit of " + std::to_string(kMaxSceneFileBytes) + " bytes while being read");
        }
        text.resize(std::min(kMaxSceneFileBytes + 1, 2 * text.size()));
      }
      const ssize_t n = ::read(fd, text.data() + done, text.size() - done);
      if (n < 0 && errno == EINTR) continue;
      if (n < 0) fail(std::string("cannot read scene file: ") + std::strerror(errno));
      if (n == 0) break;
      done += std::size_t(n);
    }
    text.resize(done);
  } catch (...) {
    ::close(fd);
    throw;
  }
  ::close(fd);
  return text;
}

json parseJson(std::string_view text, const std::string& fileName) {
  if (text.size() > kMaxSceneFileBytes) {
    throw InputError(fileName, "", "scene is " + std::to_string(text.size()) + " bytes, more than the limit of " +
                                       std::to_string(kMaxSceneFileBytes));
  }
  DomBuilder builder(fileName);
  try {
    json::sax_parse(text, &builder);
  } catch (const InputError&) {
    throw;
  } catch (const std::bad_alloc&) {
    throw InputError(fileName, builder.path(), "out of memory while parsing");
  } catch (const json::exception& e) {
    throw InputError(fileName, builder.path(), std::string("invalid JSON: ") + e.what());
  }
  return std::move(builder.root());
}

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

ImageSettings parseImage(const Field& f) {
  f.expectObject({"width", "height", "background"});
  ImageSettings image;
  if (auto w = f.find("width")) image.width = w->integer(1, kMaxImageSize);
  if (auto h = f.find("height")) image.height = h->integer(1, kMaxImageSize);
  if (auto b = f.find("background")) image.background = b->colour();
  return image;
}

CameraSettings parseCamera(const Field& f) {
  if (!f.value().is_object()) f.fail(std::string("expected an object, got ") + typeName(f.value()));
  CameraSettings cam;
  cam.type = f.require("type").choice<ProjectionType>(
      {{"perspective", ProjectionType::Perspective}, {"orthographic", ProjectionType::Orthographic}});
  if (cam.type == ProjectionType::Perspective) {
    f.expectObject({"type", "eye", "target", "up", "fovy", "near", "far", "clip_depth", "reversed_z"});
  } else {
    f.expectObject(
        {"type", "eye", "target", "up", "left", "right", "bottom", "top", "near", "far", "clip_depth", "reversed_z"});
    cam.zNear = -1.0f;  // glOrtho's usual unit cube, z_eye in [-1, 1]
    cam.zFar = 1.0f;
  }
  if (auto e = f.find("eye")) cam.eye = e->vec3();
  if (auto t = f.find("target")) cam.target = t->vec3();
  if (auto u = f.find("up")) cam.up = u->nonZeroVec3();
  const glm::vec3 forward = cam.target - cam.eye;
  auto targetField = [&] { return f.find("target") ? *f.find("target") : f; };
  if (forward == glm::vec3(0.0f)) targetField().fail("target equals eye: no viewing direction");
  // glm::lookAt normalizes target - eye in float, squaring its length: the
  // square must be a normal float, else the view is 0 / 0 (and used to be
  // reported as "up is parallel to the viewing direction").
  if (const float squared = glm::dot(forward, forward); !(squared >= kMinNormalFloat && std::isfinite(squared))) {
    targetField().fail("target - eye has length " + formatNumber(glm::length(glm::dvec3(forward))) +
                       " (in float: must be in [1.1e-19, 1.8e19], since glm::lookAt squares it)");
  }
  // |forward x up| / (|forward| |up|) is sin of their angle. Below 1e-6
  // (float rounding of the unit vectors is ~6e-8) glm::lookAt's
  // normalize(cross) would amplify rounding into an arbitrary basis. `up`
  // is scaled by a power of two first (any length works, 1e-45 included).
  const float sine = glm::length(glm::cross(glm::normalize(forward), glm::normalize(unitScale(cam.up))));
  if (!(sine > 1e-6f)) (f.find("up") ? *f.find("up") : f).fail("up is parallel to the viewing direction");

  if (auto c = f.find("clip_depth")) {
    cam.depth.range = c->choice<raster::ClipDepthRange>(
        {{"negative_one_to_one", raster::ClipDepthRange::NegativeOneToOne},
         {"zero_to_one", raster::ClipDepthRange::ZeroToOne}});
  }
  if (auto r = f.find("reversed_z")) cam.depth.reversed = r->boolean();
  if (auto n = f.find("near")) cam.zNear = n->numberFloat();
  if (auto fa = f.find("far")) cam.zFar = fa->numberFloat();
  auto farField = [&] { return f.find("far") ? *f.find("far") : f; };
  if (cam.type == ProjectionType::Perspective) {
    if (auto fovy = f.find("fovy")) {
      cam.fovyDegrees = fovy->numberFloat();
      if (!(cam.fovyDegrees > 0.0f && cam.fovyDegrees < 180.0f)) fovy->fail("fovy must be in (0, 180) degrees");
    }
    if (!(cam.zNear > 0.0f)) (f.find("near") ? *f.find("near") : f).fail("near must be > 0 for a perspective camera");
    if (!(cam.zFar > cam.zNear)) farField().fail("far must be > near");
    // Float depth: window depth is about 1 - near / d (far >> near), which
    // rounds to 1, the far plane, where a "less" test against the cleared
    // depth drops the fragment, once d passes ~near * 2^24; with near below
    // far * 2^-20 that happens inside [near, far] (2^-20, not 2^-24: 16 ulps
    // of margin for the rounding of interpolated depth; a near of 1e-45
    // used to give an empty image). Reversed depth in the OpenGL range has
    // the same limit (its clip z is -d + 2 near, rounded to float).
    // Reversed depth in [0, w] stores ~near / d instead, a float of full
    // relative precision down to near / far: only that must stay a normal
    // float (2^-100 leaves 2^26 of margin above FLT_MIN for the depth row's
    // entry near / (far - near) and its products).
    const bool reversedZeroToOne = cam.depth.reversed && cam.depth.range == raster::ClipDepthRange::ZeroToOne;
    const int exponent = reversedZeroToOne ? -100 : -20;
    if (!(double(cam.zNear) >= std::ldexp(double(cam.zFar), exponent))) {
      (f.find("near") ? *f.find("near") : f)
          .fail("near must be >= far * 2^" + std::to_string(exponent) + " = " +
                formatNumber(std::ldexp(double(cam.zFar), exponent)) +
                (reversedZeroToOne ? " (near / far must be a normal float for reversed depth)"
                                   : " (float depth cannot tell farther depths from the far plane; "
                                     "\"reversed_z\": true with \"clip_depth\": \"zero_to_one\" allows near down to far * 2^-100)"));
    }
  } else {
    if (auto l = f.find("left")) cam.left = l->numberFloat();
    if (auto r = f.find("right")) cam.right = r->numberFloat();
    if (auto b = f.find("bottom")) cam.bottom = b->numberFloat();
    if (auto t = f.find("top")) cam.top = t->numberFloat();
    if (cam.left == cam.right) (f.find("right") ? *f.find("right") : f).fail("left equals right");
    if (cam.bottom == cam.top) (f.find("top") ? *f.find("top") : f).fail("bottom equals top");
    if (cam.zNear == cam.zFar) farField().fail("near equals far");
  }
  // The matrices as the renderer will use them, in float: an entry that
  // overflows (far * near beyond FLT_MAX / 2, an orthographic window 1e-45
  // wide, right - left overflowing, a fovy that underflows) would draw
  // nothing or garbage, so it is refused naming the field it comes from.
  // Column-major: [0] and [3][0] come from fovy/left/right, [1] and [3][1]
  // from fovy/bottom/top, [2] and [3][2] from near/far; the view from eye.
  // The narrowest image (1 x kMaxImageSize) gives the largest x scale.
  const shading::Camera m = cameraMatrices(cam, 1, kMaxImageSize);
  // A diagonal entry of 0 (right - left overflowing to infinity gives
  // 2 / inf) flattens the view as surely as an infinite one.
  auto finiteColumn = [](const glm::mat4& a, int c) {
    return std::isfinite(a[c][0]) && std::isfinite(a[c][1]) && std::isfinite(a[c][2]) && std::isfinite(a[c][3]) &&
           (c == 3 || a[c][c] != 0.0f);
  };
  auto fieldOf = [&](const char* a, const char* b) { return f.find(b) ? *f.find(b) : f.find(a) ? *f.find(a) : f; };
  const bool persp = cam.type == ProjectionType::Perspective;
  const glm::mat4& p = m.clipFromEye;
  if (!finiteColumn(p, 0) || !std::isfinite(p[3][0])) {
    (persp ? fieldOf("fovy", "fovy") : fieldOf("left", "right"))
        .fail(persp ? "fovy is too small: the projection's 1 / tan(fovy / 2) overflows a float"
                    : "2 / (right - left) or (right + left) / (right - left) overflows a float (or right - left does)");
  }
  if (!finiteColumn(p, 1) || !std::isfinite(p[3][1])) {
    (persp ? fieldOf("fovy", "fovy") : fieldOf("bottom", "top"))
        .fail(persp ? "fovy is too small: the projection's 1 / tan(fovy / 2) overflows a float"
                    : "2 / (top - bottom) or (top + bottom) / (top - bottom) overflows a float (or top - bottom does)");
  }
  if (!finiteColumn(p, 2) || !std::isfinite(p[3][2])) {
    fieldOf("near", "far")
        .fail(persp ? "2 * far * near overflows a float in the projection (far must be at most 1.7e38 = FLT_MAX / 2, "
                      "and far * near at most that)"
                    : "2 / (far - near) or (far + near) / (far - near) overflows a float (or far - near does)");
  }
  for (int c = 0; c < 4; ++c) {
    if (!finiteColumn(m.eyeFromWorld, c)) {
      (f.find("eye") ? *f.find("eye") : f).fail("eye is too far from the origin: the view matrix overflows a float");
    }
  }
  return cam;
}

// `nearer` is the default func: "less", or "greater" for reversed depth.
raster::DepthState parseDepth(const Field& f, raster::DepthFunc nearer) {
  f.expectObject({"test", "func", "write"});
  using raster::DepthFunc;
  raster::DepthState depth;
  depth.func = nearer;
  if (auto t = f.find("test")) depth.test = t->boolean();
  if (auto fn = f.find("func")) {
    depth.func = fn->choice<DepthFunc>({{"never", DepthFunc::Never},
                                        {"less", DepthFunc::Less},
                                        {"lequal", DepthFunc::LEqual},
                                        {"equal", DepthFunc::Equal},
                                        {"greater", DepthFunc::Greater},
                                        {"gequal", DepthFunc::GEqual},
                                        {"notequal", DepthFunc::NotEqual},
                                        {"always", DepthFunc::Always}});
  }
  if (auto w = f.find("write")) depth.write = w->boolean();
  return depth;
}

shading::Light parseLight(const Field& f) {
  f.expectObject({"position", "ambient", "diffuse", "specular", "attenuation", "frame", "spot"});
  shading::Light light;
  if (auto p = f.find("position")) {
    const auto v = p->numbers(4);
    light.position = {v[0], v[1], v[2], v[3]};
    // Only the lecture's two cases: a point (w = 1) or a direction (w = 0).
    if (v[3] != 0.0f && v[3] != 1.0f) p->at(3).fail("w must be 1 (positional light) or 0 (distant light)");
    if (v[3] == 0.0f && v[0] == 0.0f && v[1] == 0.0f && v[2] == 0.0f) {
      p->fail("a distant light (w = 0) needs a non-zero direction");
    }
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

glm::mat4 parseTransform(const Field& f) {
  f.expectObject({"translate", "rotate", "scale"});
  glm::vec3 translate(0.0f), scale(1.0f);
  glm::mat4 rotation(1.0f);
  if (auto t = f.find("translate")) translate = t->vec3();
  if (auto r = f.find("rotate")) {
    r->expectObject({"axis", "degrees"});
    const glm::vec3 axis = r->require("axis").nonZeroVec3();
    const float degrees = r->require("degrees").numberFloat();
    // unitScale: an axis of length 1e-45 or 1e38 normalizes in float too
    // (its squared length would underflow or overflow), and others exactly
    // as before.
    rotation = glm::rotate(glm::mat4(1.0f), glm::radians(degrees), glm::normalize(unitScale(axis)));
  }
  if (auto s = f.find("scale")) {
    if (s->value().is_number()) {
      scale = glm::vec3(s->numberFloat());
      if (scale.x == 0.0f) s->fail("scale must be non-zero (the normal matrix needs an inverse)");
    } else if (s->value().is_array()) {
      scale = s->vec3();
      for (int i = 0; i < 3; ++i) {
        if (scale[i] == 0.0f) s->at(std::size_t(i)).fail("scale must be non-zero (the normal matrix needs an inverse)");
      }
    } else {
      s->fail(std::string("expected a number or [x, y, z], got ") + typeName(s->value()));
    }
  }
  // T * R * S: scale in the model frame, then rotate, then translate.
  return glm::translate(glm::mat4(1.0f), translate) * rotation * glm::scale(glm::mat4(1.0f), scale);
}

// A shape's parameter checks name the field; the vertex cap is checked by the shape itself.
template <class MakeFn, class Params>
shading::Mesh buildShape(const Field& f, MakeFn make, const Params& params) {
  try {
    return make(params);
  } catch (const std::invalid_argument& e) {
    f.fail(e.what());
  }
}

// Called with a shape's field and counts before the shape is built.
using BeforeBuild = std::function<void(const Field&, const ShapeCounts&)>;

shading::Mesh parseShape(const Field& mesh, std::string& shapeName, ShapeDescription& shape,
                         const BeforeBuild& beforeBuild) {
  mesh.expectObject({"sphere", "cube", "plane", "torus"});
  if (mesh.value().size() != 1) mesh.fail("expected exactly one shape key: sphere, cube, plane or torus");
  const std::string key = mesh.value().begin().key();
  const Field f = mesh.require(key);
  shapeName = key;
  const std::string maxSegments = std::to_string(kMaxShapeSegments);
  if (key == "sphere") {
    f.expectObject({"stacks", "slices", "radius"});
    SphereParams p;
    if (auto s = f.find("stacks")) p.stacks = s->integer(2, kMaxShapeSegments);
    if (auto s = f.find("slices")) p.slices = s->integer(3, kMaxShapeSegments);
    if (auto r = f.find("radius")) p.radius = r->numberAbove(0.0);
    shape = p;
    beforeBuild(f, shapeCounts(p));
    return buildShape(f, makeSphere, p);
  }
  if (key == "cube") {
    f.expectObject({"size"});
    CubeParams p;
    if (auto s = f.find("size")) p.size = s->numberAbove(0.0);
    shape = p;
    beforeBuild(f, shapeCounts(p));
    return buildShape(f, makeCube, p);
  }
  if (key == "plane") {
    f.expectObject({"size", "subdivisions"});
    PlaneParams p;
    if (auto s = f.find("size")) p.size = s->numberAbove(0.0);
    if (auto s = f.find("subdivisions")) p.subdivisions = s->integer(1, kMaxShapeSegments);
    shape = p;
    beforeBuild(f, shapeCounts(p));
    return buildShape(f, makePlane, p);
  }
  f.expectObject({"major_radius", "minor_radius", "major_segments", "minor_segments"});
  TorusParams p;
  if (auto r = f.find("major_radius")) p.majorRadius = r->numberAbove(0.0);
  if (auto r = f.find("minor_radius")) p.minorRadius = r->numberAbove(0.0);
  if (!(p.minorRadius < p.majorRadius)) {
    (f.find("minor_radius") ? *f.find("minor_radius") : f).fail("minor_radius must be smaller than major_radius");
  }
  if (auto s = f.find("major_segments")) p.majorSegments = s->integer(3, kMaxShapeSegments);
  if (auto s = f.find("minor_segments")) p.minorSegments = s->integer(3, kMaxShapeSegments);
  shape = p;
  beforeBuild(f, shapeCounts(p));
  return buildShape(f, makeTorus, p);
}

}  // namespace

shading::Camera cameraMatrices(const CameraSettings& s, int width, int height) {
  shading::Camera camera;
  // up scaled by a power of two: the same view (glm::lookAt only uses its
  // direction, and the scaling is exact), for any length of up.
  camera.eyeFromWorld = glm::lookAt(s.eye, s.target, unitScale(s.up));
  if (s.type == ProjectionType::Perspective) {
    camera.clipFromEye = raster::perspectiveProjection(glm::radians(s.fovyDegrees), float(width) / float(height),
                                                       s.zNear, s.zFar, s.depth);
  } else {
    camera.clipFromEye = raster::orthographicProjection(s.left, s.right, s.bottom, s.top, s.zNear, s.zFar, s.depth);
  }
  return camera;
}

Scene loadSceneFile(const std::filesystem::path& file, std::uint64_t maxMemoryBytes) {
  return parseScene(readSceneText(file, file.string()), file, maxMemoryBytes);
}

Scene parseScene(std::string_view text, const std::filesystem::path& file, std::uint64_t maxMemoryBytes) {
  // assimp's child process may allocate up to the same limit (mesh_loader.h).
  MeshImportOptions options;
  options.memoryBytes = maxMemoryBytes;
  const MeshSource meshes = [&options](const std::filesystem::path& meshFile, const std::string& sceneFile,
                                       const std::string& field) {
    return loadMesh(meshFile, sceneFile, field, options);
  };
  return parseScene(text, file, meshes, maxMemoryBytes);
}

Scene parseScene(std::string_view text, const std::filesystem::path& file, const MeshSource& meshes,
                 std::uint64_t maxMemoryBytes) {
  const std::string fileName = file.string();
  const json root = parseJson(text, fileName);
  const Field top(fileName, root, "");
  top.expectObject({"description", "image", "camera", "cull", "depth", "shading", "specular_model",
                    "shininess_model", "global_ambient", "lights", "materials", "objects"});

  Scene scene;
  scene.file = file;
  if (auto d = top.find("description")) d->string();  // documentation only; must be a string
  if (auto i = top.find("image")) scene.image = parseImage(*i);
  scene.cameraSettings = parseCamera(top.require("camera"));
  scene.camera = cameraMatrices(scene.cameraSettings, scene.image.width, scene.image.height);
  if (auto c = top.find("cull")) {
    using raster::CullMode;
    scene.raster.cull = c->choice<CullMode>({{"back", CullMode::Back}, {"front", CullMode::Front}, {"none", CullMode::None}});
  }
  scene.raster.clipDepth = scene.cameraSettings.depth.range;
  scene.raster.depth.func = raster::nearerPasses(scene.cameraSettings.depth);
  if (auto d = top.find("depth")) scene.raster.depth = parseDepth(*d, scene.raster.depth.func);

  shading::ShadingPath scenePath = shading::ShadingPath::Phong;
  if (auto s = top.find("shading")) scenePath = parseShadingPath(*s);
  if (auto s = top.find("specular_model")) scene.lighting.specularModel = parseSpecularModel(*s);
  shading::SpecularModel shininessModel = scene.lighting.specularModel;
  if (auto s = top.find("shininess_model")) shininessModel = parseSpecularModel(*s);
  if (auto g = top.find("global_ambient")) scene.lighting.globalAmbient = g->colour();

  if (auto lights = top.find("lights")) {
    lights->expectArray();
    if (lights->value().size() > std::size_t(kMaxLights)) {
      lights->fail("at most " + std::to_string(kMaxLights) + " lights, got " + std::to_string(lights->value().size()));
    }
    for (std::size_t i = 0; i < lights->value().size(); ++i) scene.lighting.lights.push_back(parseLight(lights->at(i)));
  }

  std::map<std::string, shading::Material> materials;
  if (auto m = top.find("materials")) {
    if (!m->value().is_object()) m->fail(std::string("expected an object of named materials, got ") + typeName(m->value()));
    for (auto it = m->value().begin(); it != m->value().end(); ++it) {
      if (it.key().empty()) m->fail("a material name must not be empty");
      const Field entry = m->require(it.key());
      shading::Material material = parseMaterial(entry);
      if (shininessModel != scene.lighting.specularModel) {
        material.shininess = shading::convertShininess(material.shininess, shininessModel, scene.lighting.specularModel);
      }
      materials.emplace(it.key(), material);
    }
  }
  auto lookUpMaterial = [&](const Field& f) {
    const std::string name = f.string();
    auto it = materials.find(name);
    if (it == materials.end()) {
      std::string known;
      for (const auto& [n, m] : materials) known += (known.empty() ? "" : ", ") + n;
      f.fail("unknown material \"" + name + "\" (defined: " + (known.empty() ? "none" : known) + ")");
    }
    return it->second;
  };

  // What the objects loaded so far hold (mesh and prepared arrays), so that
  // the next shape is refused before it is built when it would not fit.
  std::uint64_t heldBytes = kProcessBaseBytes;
  auto checkObjectMemory = [&](const Field& where, std::uint64_t vertices, std::uint64_t triangles,
                               shading::ShadingPath path, const char* what) {
    const MeshCounts counts{vertices, triangles, path};
    const std::uint64_t bytes = meshBytes(counts) + preparedBytes(counts);
    if (bytes > maxMemoryBytes || heldBytes > maxMemoryBytes - bytes) {
      where.fail(std::string(what) + " of " + std::to_string(vertices) + " vertices and " +
                 std::to_string(triangles) + " triangles needs about " + formatBytes(bytes) +
                 " to load and prepare; with the objects before it (and the process) about " +
                 formatBytes(heldBytes + bytes) + ", more than the memory limit of " + formatBytes(maxMemoryBytes) +
                 " (--max-memory)");
    }
    heldBytes += bytes;
  };

  if (auto objects = top.find("objects")) {
    objects->expectArray();
    for (std::size_t i = 0; i < objects->value().size(); ++i) {
      // A shape or mesh too large for this machine's memory is named, not a bare std::bad_alloc.
      try {
        const Field f = objects->at(i);
        f.expectObject({"name", "mesh", "transform", "material", "back_material", "shading"});
        SceneObject object;
        // The path first: the flat paths' prepared arrays count in the memory check.
        object.surface.path = scenePath;
        if (auto s = f.find("shading")) object.surface.path = parseShadingPath(*s);
        const Field mesh = f.require("mesh");
        if (mesh.value().is_string()) {
          const std::string path = mesh.string();
          if (path.empty()) mesh.fail("mesh path is empty");
          const std::filesystem::path meshPath =
              std::filesystem::path(path).is_absolute() ? std::filesystem::path(path) : file.parent_path() / path;
          object.mesh = meshes(meshPath, fileName, mesh.path());
          object.meshFile = meshPath;
          checkObjectMemory(mesh, object.mesh.positions.size(), object.mesh.indices.size() / 3,
                            object.surface.path, "the mesh");
          // Smooth normals once at load, not per frame inside the draw.
          if (object.mesh.normals.empty()) {
            object.mesh.normals = shading::smoothNormals(object.mesh.positions, object.mesh.indices);
          }
          object.name = path;
        } else if (mesh.value().is_object()) {
          object.mesh = parseShape(mesh, object.name, object.shape, [&](const Field& shape, const ShapeCounts& c) {
            checkObjectMemory(shape, c.vertices, c.triangles, object.surface.path, "the shape");
          });
        } else {
          mesh.fail(std::string("expected a mesh file path or a shape object, got ") + typeName(mesh.value()));
        }
        if (auto n = f.find("name")) object.name = n->string();
        if (auto t = f.find("transform")) object.worldFromModel = parseTransform(*t);
        if (auto m = f.find("material")) object.surface.front = lookUpMaterial(*m);
        if (auto b = f.find("back_material")) object.surface.back = lookUpMaterial(*b);
        scene.objects.push_back(std::move(object));
      } catch (const std::bad_alloc&) {
        throw InputError(fileName, objects->at(i).path(), "out of memory building this object");
      }
    }
  }
  return scene;
}

}  // namespace tessera::scenes
