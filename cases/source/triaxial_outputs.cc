#include "triaxial_outputs.h"

#include <cases/particle_file.h>
#include <cases/run_support.h>
#include <cases/triaxial.h>

#include <io/atomic_file.h>
#include <io/fields.h>
#include <io/history_table.h>

#include <iostream>
#include <mutex>

namespace cases
{
  namespace
  {
    std::mutex output_mutex;
  } // namespace


  void
  say(const std::string &line)
  {
    std::lock_guard<std::mutex> lock(output_mutex);
    std::cout << line << std::endl;
  }


  void
  write_parameters(const std::string &directory, const TriaxialParameters &p)
  {
    io::AtomicFile file(directory + "/parameters.prm");
    file.stream() << p.parameters_text;
    file.commit();
  }


  void
  picture(const dem::System      &system,
          const SpecimenBoundary &boundary,
          const std::string      &directory,
          const std::string      &name,
          const std::string      &title)
  {
    const std::string base = directory + "/" + name;
    write_snapshot(base + ".csv", system);
    write_boundary(directory + "/boundary_" + name + ".csv", system.walls());
    std::vector<std::string> arguments = {base + ".csv",
                                          "--boundary",
                                          directory + "/boundary_" + name +
                                            ".csv",
                                          "--output",
                                          base + ".png",
                                          "--title",
                                          title};
    const std::string        frame     = directory + "/frame_" + name + ".csv";
    if (boundary.write_outline(frame))
      arguments.insert(arguments.end(), {"--frame", frame});
    run_plot("plot_specimen.py", arguments);
  }


  void
  write_history(const std::string &path, const std::vector<HistoryRow> &rows)
  {
    io::AtomicFile file(path);
    std::ostream  &out = file.stream();
    io::write_csv_header<HistoryRow>(out);
    for (const HistoryRow &r : rows)
      io::write_csv_row(out, r);
    file.commit();

    // The same table in HDF5 beside the CSV (history.h5).
    const io::HistoryTable table = io::table_of(rows);
    const std::string      h5 =
      path.size() > 4 && path.substr(path.size() - 4) == ".csv" ?
             path.substr(0, path.size() - 4) + ".h5" :
             path + ".h5";
    io::write_history_table(h5, table);
  }
} // namespace cases
