// The worker thread of fem::ElasticBody (solve_thread.h).

#include "solve_thread.h"

#include <chrono>
#include <utility>

namespace fem
{
  StepWorker::StepWorker()
    : thread([this]() { loop(); })
  {}



  StepWorker::~StepWorker()
  {
    {
      std::lock_guard<std::mutex> lock(mutex);
      stopping = true;
    }
    wake.notify_one();
    thread.join();
  }



  template <typename Predicate>
  bool
  StepWorker::poll(const Predicate &ready)
  {
    const auto end =
      std::chrono::steady_clock::now() + std::chrono::microseconds(200);
    // (Yielding, the poll gives way to any other thread that is ready
    // to run on this core.)
    for (unsigned int k = 1;; ++k)
      if (ready())
        return true;
      else if (k % 16 == 0 && std::chrono::steady_clock::now() > end)
        return false;
      else
        std::this_thread::yield();
  }



  void
  StepWorker::run(std::function<void()> new_job)
  {
    {
      std::lock_guard<std::mutex> lock(mutex);
      job = std::move(new_job);
      pending.store(true, std::memory_order_release);
    }
    wake.notify_one();
  }



  void
  StepWorker::wait()
  {
    if (!poll([this]() { return !pending.load(std::memory_order_acquire); }))
      {
        std::unique_lock<std::mutex> lock(mutex);
        done.wait(lock, [this]() {
          return !pending.load(std::memory_order_acquire);
        });
      }
    if (error)
      std::rethrow_exception(std::exchange(error, nullptr));
  }



  void
  StepWorker::loop()
  {
    while (true)
      {
        poll([this]() { return pending.load(std::memory_order_acquire); });
        std::function<void()> current;
        {
          std::unique_lock<std::mutex> lock(mutex);
          wake.wait(lock, [this]() {
            return stopping || pending.load(std::memory_order_acquire);
          });
          if (!pending.load(std::memory_order_acquire))
            return;
          current = std::move(job);
        }
        try
          {
            current();
          }
        catch (...)
          {
            error = std::current_exception();
          }
        {
          std::lock_guard<std::mutex> lock(mutex);
          pending.store(false, std::memory_order_release);
        }
        done.notify_all();
      }
  }
} // namespace fem
