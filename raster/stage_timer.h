// stage_timer.h — wall-clock lap timer for the per-stage statistics.
#pragma once

#include <chrono>

namespace tessera::raster {

class StageTimer {
 public:
  StageTimer() : last_(std::chrono::steady_clock::now()) {}
  // Milliseconds since construction or the previous lap.
  double lapMs() {
    const auto now = std::chrono::steady_clock::now();
    const double ms = std::chrono::duration<double, std::milli>(now - last_).count();
    last_ = now;
    return ms;
  }

 private:
  std::chrono::steady_clock::time_point last_;
};

}  // namespace tessera::raster
