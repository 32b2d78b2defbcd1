#include "raster/parallel.h"

#include <stdexcept>
#include <string>

#include <tbb/blocked_range.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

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
  impl_->arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, count, grain == 0 ? 1 : grain),
                      [&](const tbb::blocked_range<std::size_t>& r) { fn(ctx, r.begin(), r.end()); });
  });
}

}  // namespace tessera::raster
