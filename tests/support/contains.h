// contains.h — whether a text (a command's output, a message, an emitted
// shader) holds a piece of text: the check that the tests of several rooms
// make, in one place.
#pragma once

#include <string>

namespace tessera::testing {

inline bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

}  // namespace tessera::testing
