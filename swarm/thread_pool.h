// A persistent pool for the tick: Run() executes one function on every thread (the caller is
// thread 0) and returns when all have finished. No allocation and no lock per call: workers spin
// briefly on a generation counter, then sleep on it (C++20 atomic wait).
#pragma once

#include <atomic>
#include <cstdint>
#include <thread>
#include <vector>

namespace cfswarm {

class ThreadPool {
 public:
  explicit ThreadPool(int num_threads);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  int size() const { return static_cast<int>(workers_.size()) + 1; }

  // fn(int thread_index) on every thread; fn must outlive the call (it is not copied).
  template <class F>
  void Run(F& fn) {
    RunImpl([](void* ctx, int thread) { (*static_cast<F*>(ctx))(thread); }, &fn);
  }

 private:
  using Task = void (*)(void*, int);
  void RunImpl(Task task, void* ctx);
  void WorkerLoop(int thread);

  std::vector<std::thread> workers_;
  Task task_ = nullptr;
  void* ctx_ = nullptr;
  std::atomic<bool> stop_{false};
  // Written by one side and polled by the other: one cache line each.
  alignas(64) std::atomic<std::uint32_t> generation_{0};  // 32 bits: futex-backed wait
  alignas(64) std::atomic<int> pending_{0};
  char padding_[64 - sizeof(std::atomic<int>)];
};

}  // namespace cfswarm
