#ifndef cases_run_support_h
#define cases_run_support_h

#include <chrono>
#include <mutex>
#include <string>
#include <vector>

namespace cases
{
  /**
   * A one-line progress report on standard error — phase, simulated time,
   * percentage and ETA — redrawn at most twice a second, and only when
   * standard error is a terminal.
   */
  class Progress
  {
  public:
    Progress(std::string phase, double begin, double end);
    ~Progress();

    void
    update(double time);

    /// Clears the line.
    void
    finish();

  private:
    std::string                           phase;
    double                                begin, end;
    bool                                  active;
    std::chrono::steady_clock::time_point start, last;
  };

  /**
   * Runs `plots/<script>` with Debian's python3 (the interpreter found at
   * configure time) and the given arguments. A failing plot is reported on
   * standard error; the run's results stand without it. Returns success
   * (true when a PlotBatch queues it).
   */
  bool
  run_plot(const std::string              &script,
           const std::vector<std::string> &arguments);

  /**
   * The plots asked for (run_plot) while a PlotBatch is the calling
   * thread's batch are queued and drawn together by one Python process
   * (plots/plot_batch.py) when the outermost batch ends or draw() is
   * called: Python and matplotlib start once for all of them instead of
   * once per plot (about 0.4 s a start). A batch made while the thread
   * has one joins it; the workers of a pool join their maker's batch with
   * PlotBatch::Join. run_plot then returns true (queued); a failing plot is
   * reported when the batch is drawn.
   */
  class PlotBatch
  {
  public:
    PlotBatch();
    /// Draws the queued plots if this is the outermost batch.
    ~PlotBatch();
    PlotBatch(const PlotBatch &) = delete;
    PlotBatch &
    operator=(const PlotBatch &) = delete;

    /// Draws the plots queued so far (all of the outermost batch's).
    void
    draw();

    /// Makes a batch the calling thread's while it lives.
    class Join
    {
    public:
      explicit Join(PlotBatch *batch);
      ~Join();
      Join(const Join &) = delete;
      Join &
      operator=(const Join &) = delete;

    private:
      PlotBatch *previous;
    };

  private:
    friend bool
    run_plot(const std::string &, const std::vector<std::string> &);

    struct Job
    {
      std::string              script;
      std::vector<std::string> arguments;
    };

    PlotBatch       *outer;
    std::mutex       mutex;
    std::vector<Job> jobs;
  };

  /// The value with the given number of significant digits, for messages.
  std::string
  short_number(double value, int digits = 4);

  /**
   * " (a, b, c)": those of the files `names` (relative to `directory`; a
   * name ending in '/' is a directory) that exist, in the given order, for
   * the closing line of a command; "" if none does. A closing line names
   * only what was written: no model.json when no model was fitted, no
   * plots when they are off or failed.
   */
  std::string
  written_files(const std::string              &directory,
                const std::vector<std::string> &names);

  /// Whether plots are made (false if DEMFEM_NO_PLOTS is set, e.g. in tests).
  bool
  plots_enabled();
} // namespace cases

#endif
