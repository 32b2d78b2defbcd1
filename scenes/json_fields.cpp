// json_fields.cpp — the DOM builder behind parseJson and the message
// helpers of Field; see json_fields.h.
// Inputs: scene text and its file name -> a json DOM, or an InputError.
// Does not: interpret any key (the parse_*.cpp files do).
#include "scenes/json_fields.h"

#include <new>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "scenes/scene_file.h"

namespace tessera::scenes::detail {
namespace {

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

}  // namespace

const char* typeName(const json& j) {
  if (j.is_number_integer()) return "an integer";
  if (j.is_number()) return "a number";
  if (j.is_string()) return "a string";
  if (j.is_boolean()) return "a boolean";
  if (j.is_array()) return "an array";
  if (j.is_object()) return "an object";
  return "null";
}

std::string formatNumber(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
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

}  // namespace tessera::scenes::detail
