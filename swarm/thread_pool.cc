#include "swarm/thread_pool.h"

#include <chrono>
#include <stdexcept>

namespace cfswarm {
namespace {

// No PAUSE instruction: under KVM, a PAUSE loop triggers pause-loop exits and the hypervisor
// deschedules the spinning vCPU, which costs several microseconds per tick (measured here).
inline void CpuRelax() { std::atomic_signal_fence(std::memory_order_seq_cst); }

// How long a thread spins before it sleeps. Waking a sleeping thread costs about 10 us on the
// 2-vCPU machines we measure on (a halted vCPU must be kicked), several times a small swarm's
// whole tick; so threads spin through any gap shorter than this and sleep only when idle.
constexpr auto kSpinTime = std::chrono::microseconds(500);

// Spins until ready() or kSpinTime has passed; returns ready().
template <class Ready>
bool SpinUntil(Ready ready) {
  const auto deadline = std::chrono::steady_clock::now() + kSpinTime;
  for (;;) {
    for (int i = 0; i < 64; ++i) {
      if (ready()) return true;
      CpuRelax();
    }
    if (std::chrono::steady_clock::now() > deadline) return ready();
  }
}

}  // namespace

ThreadPool::ThreadPool(int num_threads) {
  if (num_threads < 1) throw std::invalid_argument("a thread pool needs at least one thread");
  for (int t = 1; t < num_threads; ++t) workers_.emplace_back([this, t] { WorkerLoop(t); });
}

ThreadPool::~ThreadPool() {
  stop_.store(true, std::memory_order_relaxed);
  generation_.fetch_add(1, std::memory_order_release);
  generation_.notify_all();
  for (auto& worker : workers_) worker.join();
}

void ThreadPool::RunImpl(Task task, void* ctx) {
  if (workers_.empty()) {
    task(ctx, 0);
    return;
  }
  task_ = task;
  ctx_ = ctx;
  pending_.store(static_cast<int>(workers_.size()), std::memory_order_relaxed);
  generation_.fetch_add(1, std::memory_order_release);
  generation_.notify_all();
  task(ctx, 0);
  for (;;) {
    if (SpinUntil([this] { return pending_.load(std::memory_order_acquire) == 0; })) return;
    const int pending = pending_.load(std::memory_order_acquire);
    if (pending != 0) pending_.wait(pending, std::memory_order_acquire);
  }
}

void ThreadPool::WorkerLoop(int thread) {
  std::uint32_t seen = 0;
  for (;;) {
    while (!SpinUntil([&] { return generation_.load(std::memory_order_acquire) != seen; })) {
      generation_.wait(seen, std::memory_order_acquire);
    }
    seen = generation_.load(std::memory_order_acquire);
    if (stop_.load(std::memory_order_relaxed)) return;
    task_(ctx_, thread);
    if (pending_.fetch_sub(1, std::memory_order_acq_rel) == 1) pending_.notify_one();
  }
}

}  // namespace cfswarm
