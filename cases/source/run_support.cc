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
  } // namespace


  bool
  run_plot(const std::string &script, const std::vector<std::string> &arguments)
  {
    if (!plots_enabled())
      return true;
    std::string command = quote(DEMFEM_PYTHON) + " " +
                          quote(std::string(DEMFEM_PLOT_DIR) + "/" + script);
    for (const std::string &a : arguments)
      command += " " + quote(a);
    std::cout.flush();
    const int status = std::system(command.c_str());
    if (status != 0)
      {
        std::cerr << "warning: the plot " << script << " failed (exit status "
                  << (WIFEXITED(status) ? WEXITSTATUS(status) : status)
                  << "); the results are complete without it\n";
        return false;
      }
    return true;
  }
} // namespace cases
