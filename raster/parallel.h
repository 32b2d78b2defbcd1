// parallel.h — the pipeline's only door to threads: a fixed-size oneTBB
// task arena and a parallel loop over an index range. TBB stays out of the
// public headers (it is linked privately by tessera_raster).
// Determinism does not depend on how the range is split: every caller writes
// disjoint outputs per index.
#pragma once

#include <cstddef>
#include <memory>
#include <utility>

namespace tessera::raster {

// Upper bound for an explicit thread count (a typo guard, not a hardware limit).
inline constexpr int kMaxThreads = 1024;

class TaskArena {
 public:
  // threads == 0: all hardware threads. Throws std::invalid_argument outside 0..kMaxThreads.
  explicit TaskArena(int threads);
  ~TaskArena();
  TaskArena(const TaskArena&) = delete;
  TaskArena& operator=(const TaskArena&) = delete;

  int threads() const { return threads_; }

  // Calls body(begin, end) on disjoint sub-ranges covering [0, count), each
  // at least `grain` long where possible, on up to threads() threads.
  template <class Body>
  void parallelFor(std::size_t count, std::size_t grain, Body&& body) {
    auto thunk = [](void* ctx, std::size_t, std::size_t b, std::size_t e) {
      (*static_cast<std::remove_reference_t<Body>*>(ctx))(b, e);
    };
    run(count, grain, thunk, &body);
  }

  // The same, calling body(worker, begin, end) where `worker` in
  // [0, threads()) identifies the thread running the sub-range: two
  // sub-ranges running at the same time never share a worker index, so a
  // caller can index per-thread scratch memory with it (no lock, no
  // allocation). Which worker runs which range is not deterministic; callers
  // must not let results depend on it.
  template <class Body>
  void parallelForWorkers(std::size_t count, std::size_t grain, Body&& body) {
    auto thunk = [](void* ctx, std::size_t worker, std::size_t b, std::size_t e) {
      (*static_cast<std::remove_reference_t<Body>*>(ctx))(worker, b, e);
    };
    run(count, grain, thunk, &body);
  }

 private:
  using RangeFn = void (*)(void*, std::size_t, std::size_t, std::size_t);
  void run(std::size_t count, std::size_t grain, RangeFn fn, void* ctx);

  struct Impl;
  int threads_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace tessera::raster
