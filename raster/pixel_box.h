// pixel_box.h — a rectangle of pixels, and its intersection and union.
#pragma once

#include <limits>

namespace tessera::raster {

// A rectangle of pixels [x0, x1) x [y0, y1), empty when x0 >= x1 or y0 >= y1:
// a screen tile (TileGrid::tileRect) or a tile's dirty box
// (Framebuffer::dirtyBoxesForClear).
struct PixelBox {
  int x0, y0, x1, y1;
  bool empty() const { return x0 >= x1 || y0 >= y1; }
  bool operator==(const PixelBox&) const = default;
};
inline constexpr PixelBox kEmptyBox{0, 0, 0, 0};
inline constexpr PixelBox kEverywhereBox{0, 0, std::numeric_limits<int>::max(), std::numeric_limits<int>::max()};
inline PixelBox intersect(const PixelBox& a, const PixelBox& b) {
  return {a.x0 > b.x0 ? a.x0 : b.x0, a.y0 > b.y0 ? a.y0 : b.y0, a.x1 < b.x1 ? a.x1 : b.x1, a.y1 < b.y1 ? a.y1 : b.y1};
}
// The smallest box holding both (an empty one adds nothing).
inline PixelBox unite(const PixelBox& a, const PixelBox& b) {
  if (a.empty()) return b;
  if (b.empty()) return a;
  return {a.x0 < b.x0 ? a.x0 : b.x0, a.y0 < b.y0 ? a.y0 : b.y0, a.x1 > b.x1 ? a.x1 : b.x1, a.y1 > b.y1 ? a.y1 : b.y1};
}

}  // namespace tessera::raster
