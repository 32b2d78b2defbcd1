#include "raster/parallel.h"

#include <stdexcept>
#include <string>

#include <tbb/blocked_range.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

// Debian's libtbb is not built with ThreadSanitizer: TSan cannot see the
// synchronization inside it (task hand-off, the small-object pool, the join)
// and reports races in TBB's own inlined code. Under TSan the same loop
// contract therefore runs on plain std::threads, which TSan does see, so it
// checks what matters here: that our loop bodies write disjoint data.
#if defined(__SANITIZE_THREAD__)
#define TESSERA_PLAIN_THREADS 1
#include <algorithm>
#include <atomic>
#include <thread>
#include <vector>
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
    fn(ctx, 0, 0, count);  // no task overhead for the serial case
    return;
  }
#if defined(TESSERA_PLAIN_THREADS)
  // Workers take grain-sized ranges from a shared counter.
  const std::size_t step = grain == 0 ? 1 : grain;
  std::atomic<std::size_t> next{0};
  auto worker = [&](std::size_t index) {
    for (std::size_t b = next.fetch_add(step); b < count; b = next.fetch_add(step)) {
      fn(ctx, index, b, std::min(count, b + step));
    }
  };
  const std::size_t ranges = (count + step - 1) / step;
  std::vector<std::thread> helpers;
  for (std::size_t i = 1; i < std::min<std::size_t>(std::size_t(threads_), ranges); ++i) helpers.emplace_back(worker, i);
  worker(0);
  for (std::thread& t : helpers) t.join();
#else
  impl_->arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, count, grain == 0 ? 1 : grain),
                      [&](const tbb::blocked_range<std::size_t>& r) {
                        // In [0, max_concurrency) = [0, threads_) inside this arena.
                        const int slot = tbb::this_task_arena::current_thread_index();
                        fn(ctx, std::size_t(slot), r.begin(), r.end());
                      });
  });
#endif
}

}  // namespace tessera::raster
