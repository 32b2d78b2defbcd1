// lane_masks.h — conversions between a packet's lanes and bit masks, and the
// generic int64 / double vectors of 8 lanes that the back end's exact edge
// arithmetic uses (lanes.h explains why generic vectors).
#pragma once

#include <bit>
#include <cstdint>
#include <cstring>

#if defined(__x86_64__) || defined(__i386__)
#include <xmmintrin.h>
#endif

#include "raster/lanes.h"

namespace tessera::raster {

// 8 lanes of int32 / int64 / double, as generic vectors (lanes.h explains why).
using Int64Vector = std::int64_t __attribute__((vector_size(kLanes * sizeof(std::int64_t))));
using DoubleVector = double __attribute__((vector_size(kLanes * sizeof(double))));

inline constexpr MaskVector kLaneBits = {1, 2, 4, 8, 16, 32, 64, 128};
inline constexpr MaskVector kLaneOffsets = {0, 1, 2, 3, 4, 5, 6, 7};
inline constexpr DoubleVector kLaneIndices = {0, 1, 2, 3, 4, 5, 6, 7};

// Lanes whose bit is set in `bits`.
inline BoolLanes lanesFromBits(LaneMask bits) { return BoolLanes{(kLaneBits & std::int32_t(bits)) != 0}; }

// For each 8-bit lane mask, the indices of its set lanes in increasing
// order, one per byte (the rest 0): pass 2 appends a partly owned block
// row's pixels with 8 unconditional stores and a popcount instead of a loop
// over the set bits, whose exit is a data-dependent branch per row.
struct SetLaneOrder {
  std::uint64_t lanes[256];
  constexpr SetLaneOrder() : lanes{} {
    for (unsigned mask = 0; mask < 256; ++mask) {
      int k = 0;
      for (unsigned l = 0; l < 8; ++l) {
        if ((mask >> l) & 1u) lanes[mask] |= std::uint64_t(l) << (8 * k++);
      }
    }
  }
};
inline constexpr SetLaneOrder kSetLaneOrder{};

// The indices of the lanes set in `bits`, in increasing order, then zeros:
// kSetLaneOrder's bytes widened to 8 lanes of int.
inline MaskVector setLaneIndices(LaneMask bits) {
  const std::uint64_t order = kSetLaneOrder.lanes[bits];
  MaskVector indices;
  if constexpr (std::endian::native == std::endian::little) {
    using ByteVector = std::uint8_t __attribute__((vector_size(kLanes)));
    ByteVector bytes;
    std::memcpy(&bytes, &order, sizeof bytes);
    indices = __builtin_convertvector(bytes, MaskVector);
  } else {
    for (int k = 0; k < kLanes; ++k) indices[k] = int((order >> (8 * k)) & 0xFFu);
  }
  return indices;
}

// The bits of the set lanes (every lane is 0 or -1, so its sign bit is its
// value). On x86 two SSE movemasks, which every target has: GCC does not turn
// the lane loop into one, and in deferred pass 2 the loop took a tenth of the
// time of a frame of small triangles (perf, the 261k-triangle sphere).
inline LaneMask bitsFromLanes(const BoolLanes& on) {
#if defined(__x86_64__) || defined(__i386__)
  __m128 low, high;
  std::memcpy(&low, &on.v, sizeof low);
  std::memcpy(&high, reinterpret_cast<const char*>(&on.v) + sizeof low, sizeof high);
  return LaneMask(_mm_movemask_ps(low)) | (LaneMask(_mm_movemask_ps(high)) << 4);
#else
  LaneMask bits = 0;
  for (int l = 0; l < kLanes; ++l) bits |= LaneMask(on.v[l] & 1) << l;
  return bits;
#endif
}

// bitsFromLanes for 8 or 16 lanes (lane l is bit l).
template <int N>
inline LaneMask bitsFromLanesOf(const BasicBoolLanes<N>& on) {
  static_assert(N == kLanes || N == 2 * kLanes);
  if constexpr (N == kLanes) {
    return bitsFromLanes(on);
  } else {
    const BoolLanes low{__builtin_shufflevector(on.v, on.v, 0, 1, 2, 3, 4, 5, 6, 7)};
    const BoolLanes high{__builtin_shufflevector(on.v, on.v, 8, 9, 10, 11, 12, 13, 14, 15)};
    return bitsFromLanes(low) | (bitsFromLanes(high) << kLanes);
  }
}

}  // namespace tessera::raster
