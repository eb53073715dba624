#include <cases/run_support.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <sstream>

namespace cases
{
  Progress::Progress(std::string phase_name, const double t0, const double t1)
    : phase(std::move(phase_name))
    , begin(t0)
    , end(t1)
    , active(isatty(STDERR_FILENO) == 1)
    , start(std::chrono::steady_clock::now())
    , last(start)
  {}


  Progress::~Progress()
  {
    finish();
  }


  void
  Progress::update(const double time)
  {
    if (!active)
      return;
    const auto now = std::chrono::steady_clock::now();
    if (now - last < std::chrono::milliseconds(500))
      return;
    last                 = now;
    const double done    = end > begin ? (time - begin) / (end - begin) : 1.0;
    const double elapsed = std::chrono::duration<double>(now - start).count();
    std::ostringstream line;
    line.precision(4);
    line << "\r  " << phase << "  t = " << time << " s  " << std::fixed
         << std::setprecision(1) << 100 * done << "%";
    if (done > 0.01)
      line << "  ETA " << static_cast<long>(elapsed * (1 - done) / done)
           << " s";
    line << "      ";
    std::cerr << line.str() << std::flush;
  }


  void
  Progress::finish()
  {
    if (active)
      std::cerr << "\r" << std::string(72, ' ') << "\r" << std::flush;
    active = false;
  }


  std::string
  short_number(const double value, const int digits)
  {
    std::ostringstream s;
    s.precision(digits);
    s << value;
    return s.str();
  }


  std::string
  written_files(const std::string              &directory,
                const std::vector<std::string> &names)
  {
    std::string list;
    for (const std::string &name : names)
      {
        const std::filesystem::path path =
          std::filesystem::path(directory) / name;
        std::error_code error;
        const bool      exists = !name.empty() && name.back() == '/' ?
                                   std::filesystem::is_directory(path, error) :
                                   std::filesystem::is_regular_file(path, error);
        if (exists)
          list += (list.empty() ? "" : ", ") + name;
      }
    return list.empty() ? "" : " (" + list + ")";
  }


  bool
  plots_enabled()
  {
    return std::getenv("DEMFEM_NO_PLOTS") == nullptr;
  }


  namespace
  {
    std::string
    quote(const std::string &s)
    {
      std::string q = "'";
      for (const char c : s)
        q += (c == '\'') ? std::string("'\\''") : std::string(1, c);
      return q + "'";
    }

    thread_local PlotBatch *current_batch = nullptr;

    /// @p s as a JSON string.
    std::string
    json_string(const std::string &s)
    {
      std::ostringstream out;
      out << '"';
      for (const char c : s)
        if (c == '"' || c == '\\')
          out << '\\' << c;
        else if (static_cast<unsigned char>(c) < 0x20)
          out << "\\u" << std::hex << std::setw(4) << std::setfill('0')
              << static_cast<int>(c) << std::dec;
        else
          out << c;
      out << '"';
      return out.str();
    }

    std::string
    plot_script(const std::string &script)
    {
      return quote(DEMFEM_PYTHON) + " " +
             quote(std::string(DEMFEM_PLOT_DIR) + "/" + script);
    }

    /// Runs the command; the exit status (-1 if it did not exit).
    int
    run_command(const std::string &command)
    {
      std::cout.flush();
      const int status = std::system(command.c_str());
      return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    }

    /// Runs one plot script; a failure is a warning.
    bool
    run_plot_now(const std::string              &script,
                 const std::vector<std::string> &arguments)
    {
      std::string command = plot_script(script);
      for (const std::string &a : arguments)
        command += " " + quote(a);
      const int status = run_command(command);
      if (status != 0)
        std::cerr << "warning: the plot " << script << " failed (exit status "
                  << status << "); the results are complete without it\n";
      return status == 0;
    }
  } // namespace


  bool
  run_plot(const std::string &script, const std::vector<std::string> &arguments)
  {
    if (!plots_enabled())
      return true;
    if (PlotBatch *batch = current_batch)
      {
        while (batch->outer != nullptr)
          batch = batch->outer;
        std::lock_guard<std::mutex> lock(batch->mutex);
        batch->jobs.push_back({script, arguments});
        return true;
      }
    return run_plot_now(script, arguments);
  }


  PlotBatch::PlotBatch()
    : outer(current_batch)
  {
    current_batch = this;
  }


  PlotBatch::~PlotBatch()
  {
    current_batch = outer;
    if (outer == nullptr)
      try
        {
          draw();
        }
      catch (...)
        {
          // A picture is never worth a second exception while unwinding.
        }
  }


  void
  PlotBatch::draw()
  {
    PlotBatch *root = this;
    while (root->outer != nullptr)
      root = root->outer;
    std::vector<Job> queued;
    {
      std::lock_guard<std::mutex> lock(root->mutex);
      queued.swap(root->jobs);
    }
    if (queued.empty())
      return;
    if (queued.size() == 1)
      {
        run_plot_now(queued[0].script, queued[0].arguments);
        return;
      }
    // The jobs go to plot_batch.py in a temporary file.
    std::string path =
      (std::filesystem::temp_directory_path() / "demfem-plots-XXXXXX.json")
        .string();
    const int descriptor = mkstemps(path.data(), 5);
    if (descriptor < 0)
      {
        std::cerr << "warning: no temporary file for the plots' batch (" << path
                  << "); " << queued.size()
                  << " plots not drawn; the results are complete without "
                     "them\n";
        return;
      }
    {
      std::ostringstream json;
      json << "[\n";
      for (std::size_t k = 0; k < queued.size(); ++k)
        {
          json << "  {\"script\": " << json_string(queued[k].script)
               << ", \"arguments\": [";
          for (std::size_t a = 0; a < queued[k].arguments.size(); ++a)
            json << (a > 0 ? ", " : "") << json_string(queued[k].arguments[a]);
          json << "]}" << (k + 1 < queued.size() ? "," : "") << "\n";
        }
      json << "]\n";
      const std::string text    = json.str();
      const bool        written = write(descriptor, text.data(), text.size()) ==
                           static_cast<ssize_t>(text.size());
      close(descriptor);
      if (!written)
        {
          std::remove(path.c_str());
          std::cerr << "warning: the plots' batch file " << path
                    << " could not be written; the results are complete "
                       "without the plots\n";
          return;
        }
    }
    const int failed =
      run_command(plot_script("plot_batch.py") + " " + quote(path));
    std::remove(path.c_str());
    if (failed != 0)
      std::cerr << "warning: "
                << (failed > 0 ? std::to_string(failed) : std::string("some"))
                << " of " << queued.size()
                << " plots drawn together by plot_batch.py failed (named "
                   "above); the results are complete without them\n";
  }


  PlotBatch::Join::Join(PlotBatch *batch)
    : previous(current_batch)
  {
    current_batch = batch;
  }


  PlotBatch::Join::~Join()
  {
    current_batch = previous;
  }
} // namespace cases
