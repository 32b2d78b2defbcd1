// oiio_threads.h — how many threads compare/ lets OpenImageIO use (private).
// Under ThreadSanitizer, OpenImageIO's and OpenEXR's worker pools live in
// uninstrumented Debian libraries, so TSan cannot see their hand-offs and
// reports races inside them: there the work stays on the calling thread (the
// same rule as scenes/image_io.cpp's for image files). Elsewhere OpenImageIO
// keeps its defaults.
#pragma once

#include <OpenImageIO/imageio.h>

namespace tessera::compare {

#if defined(__SANITIZE_THREAD__)
inline constexpr int kOiioThreads = 1;  // for ImageBufAlgo calls
#else
inline constexpr int kOiioThreads = 0;  // 0: OpenImageIO's own pool
#endif

// Call before reading or writing files.
inline void configureOiioThreads() {
#if defined(__SANITIZE_THREAD__)
  static const bool configured = [] {
    OIIO::attribute("threads", 1);
    OIIO::attribute("exr_threads", -1);  // OpenImageIO: -1 = no OpenEXR worker threads
    return true;
  }();
  (void)configured;
#endif
}

}  // namespace tessera::compare
