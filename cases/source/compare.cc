// demfem compare: the same specimen with rigid walls and with the elastic
// frame (doc/design.md §2.7), side by side.

#include <cases/compare.h>
#include <cases/run_support.h>
#include <cases/triaxial.h>
#include <dem/exceptions.h>

#include <io/atomic_file.h>
#include <mpi.h>

#include <cmath>
#include <iomanip>
#include <iostream>
#include <limits>
#include <optional>
#include <sstream>

namespace cases
{
  namespace
  {
    std::optional<HardinDrnevichModel>
    try_fit(const std::vector<BackbonePoint> &backbone)
    {
      try
        {
          return fit_hardin_drnevich(backbone);
        }
      catch (const dem::Error &)
        {
          return std::nullopt;
        }
    }
  } // namespace


  std::vector<ComparisonRow>
  compare_backbones(const std::vector<BackbonePoint> &rigid,
                    const std::vector<BackbonePoint> &elastic)
  {
    if (rigid.size() != elastic.size())
      throw dem::Error("compare: the two sweeps have different amplitudes");
    std::vector<ComparisonRow> rows;
    for (std::size_t k = 0; k < rigid.size(); ++k)
      {
        const BackbonePoint &r = rigid[k], &e = elastic[k];
        const double         s0 = r.amplitude;
        rows.push_back(
          {"strain_amplitude", s0, r.strain_amplitude, e.strain_amplitude});
        rows.push_back(
          {"stress_amplitude", s0, r.stress_amplitude, e.stress_amplitude});
        rows.push_back(
          {"secant_modulus", s0, r.secant_modulus, e.secant_modulus});
        rows.push_back({"damping_ratio", s0, r.damping_ratio, e.damping_ratio});
      }
    const auto fit_rigid = try_fit(rigid), fit_elastic = try_fit(elastic);
    if (fit_rigid && fit_elastic)
      {
        const double nan             = std::numeric_limits<double>::quiet_NaN();
        const HardinDrnevichModel &r = *fit_rigid, &e = *fit_elastic;
        rows.push_back({"E_max", nan, r.initial_modulus, e.initial_modulus});
        rows.push_back(
          {"sigma_ult", nan, r.ultimate_stress, e.ultimate_stress});
        rows.push_back(
          {"G_max", nan, r.initial_shear_modulus, e.initial_shear_modulus});
        rows.push_back(
          {"gamma_r", nan, r.reference_shear_strain, e.reference_shear_strain});
        rows.push_back(
          {"D_max", nan, r.max_damping_ratio, e.max_damping_ratio});
        rows.push_back(
          {"r_squared", nan, r.axial.r_squared, e.axial.r_squared});
      }
    return rows;
  }


  void
  write_comparison_csv(const std::string                &path,
                       const std::vector<ComparisonRow> &rows)
  {
    io::AtomicFile file(path);
    std::ostream  &out = file.stream();
    out << std::setprecision(17)
        << "quantity,amplitude,rigid,elastic,difference,relative_difference\n";
    for (const ComparisonRow &row : rows)
      {
        out << row.quantity << ',';
        if (std::isfinite(row.amplitude))
          out << row.amplitude;
        const double difference = row.elastic - row.rigid;
        out << ',' << row.rigid << ',' << row.elastic << ',' << difference
            << ',';
        if (row.rigid != 0)
          out << difference / std::abs(row.rigid);
        out << '\n';
      }
    file.commit();
  }


  void
  run_compare(const TriaxialParameters &p)
  {
    int rank = 0;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    const std::string dir = p.output_directory;
    if (rank == 0)
      io::prepare_output_directory(dir);

    // The same file twice; only the boundary differs.
    std::vector<BackbonePoint> backbones[2];
    const char                *names[2] = {"rigid", "elastic"};
    for (unsigned b = 0; b < 2; ++b)
      {
        TriaxialParameters sweep = p;
        sweep.boundary.boundary  = names[b];
        sweep.output_directory   = dir + "/" + names[b];
        sweep.parameters_text +=
          std::string("\n# demfem compare ran this sweep with "
                      "'boundary/boundary = ") +
          names[b] + "'.\n";
        if (rank == 0)
          std::cout << "compare: the sweep with the " << names[b] << " boundary"
                    << std::endl;
        backbones[b] = run_sweep(sweep);
      }
    if (rank != 0)
      return;

    write_comparison_csv(dir + "/comparison.csv",
                         compare_backbones(backbones[0], backbones[1]));
    run_plot("plot_comparison.py",
             {dir + "/rigid", dir + "/elastic", "--output-dir", dir});
    // The grains in the deformed frame at the peak of the largest
    // amplitude; without the pictures the runs wrote no peak files to draw.
    if (p.snapshots)
      {
        const std::string peak =
          amplitude_directory(dir + "/elastic", p.cyclic.amplitudes.size() - 1);
        run_plot("plot_specimen.py",
                 {peak + "/specimen_peak.csv",
                  "--boundary",
                  peak + "/boundary_specimen_peak.csv",
                  "--frame",
                  peak + "/frame_specimen_peak.csv",
                  "--output",
                  dir + "/deformed_frame.png",
                  "--title",
                  "elastic frame at peak load, s0 = " +
                    [&] {
                      std::ostringstream s;
                      s << p.cyclic.amplitudes.back();
                      return s.str();
                    }() +
                    " m"});
      }
    std::cout << "compare: results in " << dir
              << written_files(dir,
                               {"comparison.csv",
                                "comparison.png",
                                "comparison_loops.png",
                                "deformed_frame.png",
                                "rigid/",
                                "elastic/"})
              << (p.snapshots ? "" :
                                "; no deformed_frame.png: output/snapshots = "
                                "false")
              << std::endl;
  }
} // namespace cases
