#include "raster/parallel.h"

#include <stdexcept>
#include <string>

#include <tbb/blocked_range.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

// Debian's libtbb is not built with ThreadSanitizer, so TSan cannot see that
// parallel_for's join orders each stage's writes before the next stage's
// reads, and reports those as races. Under TSan we state the ordering
// ourselves: everything before the loop happens before every body, and every
// body before everything after the join. Two handles, so that bodies are not
// ordered among themselves and real races between them stay visible.
#if defined(__SANITIZE_THREAD__)
extern "C" void __tsan_acquire(void* addr);
extern "C" void __tsan_release(void* addr);
#define TESSERA_TSAN_ACQUIRE(p) __tsan_acquire(p)
#define TESSERA_TSAN_RELEASE(p) __tsan_release(p)
#else
#define TESSERA_TSAN_ACQUIRE(p) ((void)(p))
#define TESSERA_TSAN_RELEASE(p) ((void)(p))
#endif

namespace tessera::raster {

struct TaskArena::Impl {
  explicit Impl(int threads) : arena(threads) {}
  tbb::task_arena arena;
};

TaskArena::TaskArena(int threads) {
  if (threads < 0 || threads > kMaxThreads) {
    throw std::invalid_argument("thread count " + std::to_string(threads) + " outside 0.." +
                                std::to_string(kMaxThreads));
  }
  threads_ = threads == 0 ? tbb::info::default_concurrency() : threads;
  impl_ = std::make_unique<Impl>(threads_);
}

TaskArena::~TaskArena() = default;

void TaskArena::run(std::size_t count, std::size_t grain, RangeFn fn, void* ctx) {
  if (count == 0) return;
  if (threads_ == 1 || count <= grain) {
    fn(ctx, 0, count);  // no task overhead for the serial case
    return;
  }
  // Any two distinct addresses serve as TSan's handles.
  char* const forkHandle = reinterpret_cast<char*>(impl_.get());
  char* const joinHandle = forkHandle + 1;
  TESSERA_TSAN_RELEASE(forkHandle);
  impl_->arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, count, grain == 0 ? 1 : grain),
                      [&](const tbb::blocked_range<std::size_t>& r) {
                        TESSERA_TSAN_ACQUIRE(forkHandle);
                        fn(ctx, r.begin(), r.end());
                        TESSERA_TSAN_RELEASE(joinHandle);
                      });
  });
  TESSERA_TSAN_ACQUIRE(joinHandle);
}

}  // namespace tessera::raster
