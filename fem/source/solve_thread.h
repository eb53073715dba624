#ifndef fem_solve_thread_h
#define fem_solve_thread_h

// Private to fem/source (not installed): the worker thread of
// fem::ElasticBody (ElasticBodyParameters::overlap_solves, doc/design.md
// §2.8).

#include <atomic>
#include <condition_variable>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>

namespace fem
{
  /**
   * One job at a time on a thread of its own (ElasticBodyParameters::
   * overlap_solves): run() hands a job over and returns, wait() returns
   * once it is done and rethrows what it threw. Jobs come every window,
   * a few hundred microseconds apart, so the thread polls for 200 µs
   * before it sleeps (a sleeping thread needs a system call and the
   * scheduler to wake).
   */
  class StepWorker
  {
  public:
    StepWorker();

    ~StepWorker();

    void
    run(std::function<void()> new_job);

    void
    wait();

  private:
    /// True once @p ready holds, false after the polling time.
    template <typename Predicate>
    static bool
    poll(const Predicate &ready);

    void
    loop();

    std::mutex              mutex;
    std::condition_variable wake, done;
    std::function<void()>   job;
    std::atomic<bool>       pending{false};
    bool                    stopping = false;
    std::exception_ptr      error;
    std::thread             thread;
  };
} // namespace fem

#endif
