// import_estimate.cpp — assimp's memory for a mesh file, from the file; see
// import_estimate.h. The PLY header grammar (a "ply" line, "format",
// "element NAME COUNT", "property ...", "end_header") is Paul Bourke's PLY
// description (paulbourke.net/dataformats/ply), the OBJ line keywords
// Wavefront's OBJ specification (paulbourke.net/dataformats/obj).
#include "scenes/import_estimate.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <vector>

namespace tessera::scenes {
namespace {

// Counts in a header may be anything up to 2^64 and beyond: the sum is
// taken in double (exact for every integer below 2^53, and above that the
// estimate is far over any limit anyway) and saturated at 2^63.
std::uint64_t saturate(double bytes) {
  constexpr double kMax = 9223372036854775808.0;  // 2^63
  if (!(bytes < kMax)) return std::uint64_t(1) << 63;
  return std::uint64_t(std::max(bytes, 0.0));
}

std::string count(double n) {
  std::ostringstream s;
  s.precision(15);  // every count up to 2^49 in full, larger ones as 1.8e+19
  s << n;
  return s.str();
}

ImportEstimate fromFileSize(std::uint64_t fileSize, const std::string& why) {
  return {saturate(double(kImportBaseBytes) + double(fileSize) * double(kImportBytesPerFileByte)),
          why + count(double(fileSize)) + " bytes of file at " + std::to_string(kImportBytesPerFileByte) +
              " B per byte"};
}

// The header, up to and including "end_header": at most this many bytes
// (assimp-testmodels' longest PLY header is under 1 KiB; comments and
// obj_info lines are what could make one long).
constexpr std::size_t kMaxPlyHeaderBytes = 64 << 10;

// A PLY header's elements and their property counts; false when the header
// is not complete within kMaxPlyHeaderBytes or a line is malformed.
struct PlyElement {
  std::string name;
  double count = 0;
  int properties = 0;
};
bool readPlyHeader(std::istream& in, std::vector<PlyElement>& elements) {
  std::string line;
  std::size_t bytes = 0;
  bool first = true;
  while (std::getline(in, line)) {
    bytes += line.size() + 1;
    if (bytes > kMaxPlyHeaderBytes) return false;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream words(line);
    std::string keyword;
    words >> keyword;
    if (first) {
      if (keyword != "ply") return false;
      first = false;
    } else if (keyword == "end_header") {
      return true;
    } else if (keyword == "element") {
      PlyElement e;
      std::string n;
      if (!(words >> e.name >> n)) return false;
      char* end = nullptr;
      e.count = std::strtod(n.c_str(), &end);
      if (end == n.c_str() || *end != '\0' || !(e.count >= 0)) return false;
      elements.push_back(e);
    } else if (keyword == "property") {
      if (elements.empty()) return false;
      ++elements.back().properties;
    }
  }
  return false;
}

ImportEstimate estimatePly(std::istream& in, std::uint64_t fileSize) {
  std::vector<PlyElement> elements;
  if (!readPlyHeader(in, elements)) return fromFileSize(fileSize, "an unreadable PLY header: ");
  double bytes = double(kImportBaseBytes);
  std::string basis = "a PLY header of ";
  for (std::size_t i = 0; i < elements.size(); ++i) {
    const PlyElement& e = elements[i];
    const double perElement = e.name == "face" ? double(kPlyBytesPerFace)
                                               : double(kPlyBytesPerElement + kPlyBytesPerProperty * std::uint64_t(e.properties));
    bytes += e.count * perElement;
    basis += (i == 0 ? "" : i + 1 == elements.size() ? " and " : ", ") + count(e.count) + " " + e.name +
             (e.name == "face" ? "" : " (" + std::to_string(e.properties) + " properties)");
  }
  if (elements.empty()) basis += "no elements";
  return {saturate(bytes), basis};
}

bool isBlank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; }

// One pass over the file: lines whose first word is v, vn, vt or vp, and
// the index groups (words after the keyword, up to a '#') of f, l and p lines.
ImportEstimate estimateObj(std::istream& in) {
  enum class Part { LineStart, Keyword, Indices, Rest };
  Part part = Part::LineStart;
  std::string keyword;
  bool inWord = false;
  double vertexLines = 0, corners = 0;
  std::vector<char> buffer(std::size_t(1) << 20);
  while (in) {
    in.read(buffer.data(), std::streamsize(buffer.size()));
    const std::streamsize got = in.gcount();
    for (std::streamsize k = 0; k < got; ++k) {
      const char c = buffer[std::size_t(k)];
      if (c == '\n') {
        part = Part::LineStart;
        continue;
      }
      switch (part) {
        case Part::LineStart:
          if (isBlank(c)) break;
          keyword.assign(1, c);
          part = Part::Keyword;
          break;
        case Part::Keyword:
          if (!isBlank(c)) {
            if (keyword.size() < 3) keyword += c;  // longer keywords are none of ours
            else keyword = "?";
            break;
          }
          if (keyword == "v" || keyword == "vn" || keyword == "vt" || keyword == "vp") {
            ++vertexLines;
            part = Part::Rest;
          } else if (keyword == "f" || keyword == "l" || keyword == "p") {
            part = Part::Indices;
            inWord = false;
          } else {
            part = Part::Rest;
          }
          break;
        case Part::Indices:
          if (c == '#') {
            part = Part::Rest;
          } else if (isBlank(c)) {
            inWord = false;
          } else if (!inWord) {
            inWord = true;
            ++corners;
          }
          break;
        case Part::Rest:
          break;
      }
    }
  }
  return {saturate(double(kImportBaseBytes) + vertexLines * double(kObjBytesPerVertexLine) +
                   corners * double(kObjBytesPerCorner)),
          "an OBJ of " + count(vertexLines) + " vertex lines and " + count(corners) + " face corners"};
}

}  // namespace

ImportEstimate estimateImport(std::istream& file, std::uint64_t fileSize, std::string_view extension) {
  std::string ext(extension);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  const std::istream::pos_type start = file.tellg();
  char magic[3] = {};
  file.read(magic, 3);
  const bool ply = file.gcount() == 3 && magic[0] == 'p' && magic[1] == 'l' && magic[2] == 'y';
  file.clear();
  file.seekg(start);
  if (ply) return estimatePly(file, fileSize);
  if (ext == ".obj") return estimateObj(file);
  return fromFileSize(fileSize, "");
}

}  // namespace tessera::scenes
