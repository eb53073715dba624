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
  compare_ensembles(const std::vector<std::vector<BackbonePoint>> &rigid,
                    const std::vector<std::vector<BackbonePoint>> &elastic)
  {
    if (rigid.size() != elastic.size() || rigid.empty())
      throw dem::Error("compare: the two sweeps have different specimens");
    for (std::size_t s = 0; s < rigid.size(); ++s)
      if (rigid[s].size() != elastic[s].size() ||
          rigid[s].size() != rigid[0].size())
        throw dem::Error("compare: the two sweeps have different amplitudes");
    // The means (with one specimen, its values: x/1 = x).
    const std::vector<BackbonePoint> r_mean = ensemble_backbone(rigid).mean,
                                     e_mean = ensemble_backbone(elastic).mean;
    std::vector<ComparisonRow> rows;
    auto                       row = [&](const std::string         &quantity,
                   const double               amplitude,
                   const double               r,
                   const double               e,
                   const std::vector<double> &r_s,
                   const std::vector<double> &e_s) {
      rows.push_back({quantity, amplitude, r, e, paired_difference(r_s, e_s)});
    };
    // The quantities of each amplitude, by their index in
    // EnsembleBackbonePoint::quantities.
    const std::vector<std::pair<const char *, std::size_t>> quantities = {
      {"strain_amplitude", 0},
      {"stress_amplitude", 1},
      {"secant_modulus", 4},
      {"damping_ratio", 5}};
    // Every amplitude in turn, the quantities of the list at each.
    const auto amplitude_rows =
      [&](const std::vector<std::pair<const char *, std::size_t>> &list) {
        for (std::size_t k = 0; k < r_mean.size(); ++k)
          for (const auto &[name, q] : list)
            {
              std::vector<double> r_s, e_s;
              for (std::size_t s = 0; s < rigid.size(); ++s)
                {
                  r_s.push_back(backbone_quantity(rigid[s][k], q));
                  e_s.push_back(backbone_quantity(elastic[s][k], q));
                }
              row(name,
                  r_mean[k].amplitude,
                  backbone_quantity(r_mean[k], q),
                  backbone_quantity(e_mean[k], q),
                  r_s,
                  e_s);
            }
      };
    amplitude_rows(quantities);
    const auto fit_rigid = try_fit(r_mean), fit_elastic = try_fit(e_mean);
    if (fit_rigid && fit_elastic)
      {
        // The specimens whose two sweeps can be fitted give the pairs.
        std::vector<std::pair<HardinDrnevichModel, HardinDrnevichModel>> pairs;
        for (std::size_t s = 0; s < rigid.size(); ++s)
          {
            const auto r = try_fit(rigid[s]), e = try_fit(elastic[s]);
            if (r && e)
              pairs.emplace_back(*r, *e);
          }
        const double nan = std::numeric_limits<double>::quiet_NaN();
        using Get        = double (*)(const HardinDrnevichModel &);
        const std::vector<std::pair<const char *, Get>> parameters = {
          {"E_max",
           [](const HardinDrnevichModel &m) { return m.initial_modulus; }},
          {"sigma_ult",
           [](const HardinDrnevichModel &m) { return m.ultimate_stress; }},
          {"G_max",
           [](const HardinDrnevichModel &m) {
             return m.initial_shear_modulus;
           }},
          {"gamma_r",
           [](const HardinDrnevichModel &m) {
             return m.reference_shear_strain;
           }},
          {"D_max",
           [](const HardinDrnevichModel &m) { return m.max_damping_ratio; }},
          {"r_squared",
           [](const HardinDrnevichModel &m) { return m.axial.r_squared; }}};
        for (const auto &[name, get] : parameters)
          {
            std::vector<double> r_s, e_s;
            for (const auto &[r, e] : pairs)
              {
                r_s.push_back(get(r));
                e_s.push_back(get(e));
              }
            row(name, nan, get(*fit_rigid), get(*fit_elastic), r_s, e_s);
          }
      }
    // The volumetric, lateral and grain-stress quantities (doc/design.md
    // §2.6 item 6), after the rows above.
    const std::vector<std::pair<const char *, std::size_t>> later = {
      {"volumetric_strain_amplitude", 8},
      {"volumetric_strain_drift", 9},
      {"lateral_strain_amplitude", 10},
      {"lateral_strain_drift", 11},
      {"grain_stress_amplitude", 12}};
    amplitude_rows(later);
    return rows;
  }


  std::vector<ComparisonRow>
  compare_backbones(const std::vector<BackbonePoint> &rigid,
                    const std::vector<BackbonePoint> &elastic)
  {
    return compare_ensembles({rigid}, {elastic});
  }


  void
  write_comparison_csv(const std::string                &path,
                       const std::vector<ComparisonRow> &rows)
  {
    io::AtomicFile file(path);
    std::ostream  &out = file.stream();
    out << std::setprecision(17)
        << "quantity,amplitude,rigid,elastic,difference,relative_difference,"
           "n_specimens,relative_difference_ci_low,"
           "relative_difference_ci_high,resolved\n";
    for (const ComparisonRow &row : rows)
      {
        out << row.quantity << ',';
        if (std::isfinite(row.amplitude))
          out << row.amplitude;
        const double   difference = row.elastic - row.rigid;
        const Summary &d          = row.paired.relative;
        out << ',' << row.rigid << ',' << row.elastic << ',' << difference
            << ',';
        if (d.n > 0)
          out << d.mean;
        out << ',' << d.n << ',';
        if (d.n >= 2)
          out << d.ci_low << ',' << d.ci_high;
        else
          out << ',';
        out << ',' << (row.paired.resolved ? "true" : "false") << '\n';
      }
    file.commit();
  }


  void
  print_comparison_verdict(std::ostream                     &out,
                           const std::vector<ComparisonRow> &rows,
                           const double                      half_width)
  {
    const unsigned int n = rows.empty() ? 0 : rows[0].paired.relative.n;
    out << "compare: elastic - rigid, mean paired relative difference over "
        << n << " specimen(s) and its 95 % interval"
        << (n < 2 ? " (one specimen: no interval, nothing resolved)" : "")
        << ":\n";
    auto percent = [](const double x) {
      std::ostringstream s;
      s << std::fixed << std::setprecision(2) << 100 * x << " %";
      return s.str();
    };
    out << "  " << std::left << std::setw(29) << "quantity" << std::setw(12)
        << "amplitude" << std::setw(12) << "difference" << std::setw(26)
        << "95 % interval" << std::setw(16) << "verdict"
        << "specimens for +-" << 100 * half_width << " %\n";
    for (const ComparisonRow &row : rows)
      {
        const Summary &d = row.paired.relative;
        out << "  " << std::left << std::setw(29) << row.quantity
            << std::setw(12)
            << (std::isfinite(row.amplitude) ? short_number(row.amplitude) :
                                               std::string("fit"))
            << std::setw(12) << (d.n > 0 ? percent(d.mean) : std::string("-"))
            << std::setw(26)
            << (d.n >= 2 ?
                  "[" + percent(d.ci_low) + ", " + percent(d.ci_high) + "]" :
                  std::string("-"))
            << std::setw(16)
            << (row.paired.resolved ? "resolved" : "not resolved");
        const unsigned int needed = specimens_for_half_width(d, half_width);
        if (needed > 0)
          out << needed;
        else
          out << "- (needs 2 specimens to measure the spread)";
        out << '\n';
      }
    out << std::flush;
  }


  void
  run_compare(const TriaxialParameters &p)
  {
    int rank = 0;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    const std::string dir = p.output_directory;
    if (rank == 0)
      io::prepare_output_directory(dir);

    // The same file twice; only the boundary differs. Specimen s of both
    // sweeps is the same packing (seed + s): the runs are paired
    // (doc/design.md §2.11).
    SweepResult backbones[2];
    const char *names[2] = {"rigid", "elastic"};
    for (unsigned b = 0; b < 2; ++b)
      {
        TriaxialParameters sweep = p;
        sweep.boundary.boundary  = names[b];
        sweep.output_directory   = dir + "/" + names[b];
        sweep.parameters_text +=
          std::string("\n# demfem compare ran this sweep with "
                      "'boundary/boundary = ") +
          names[b] + "'.\n";
        for (std::string &text : sweep.specimen_parameters_text)
          text += std::string("\n# demfem compare ran this sweep with "
                              "'boundary/boundary = ") +
                  names[b] + "'.\n";
        if (rank == 0)
          std::cout << "compare: the sweep with the " << names[b] << " boundary"
                    << std::endl;
        backbones[b] = run_ensemble_sweep(sweep);
      }
    if (rank != 0)
      return;

    const std::vector<ComparisonRow> rows =
      compare_ensembles(backbones[0].specimens, backbones[1].specimens);
    write_comparison_csv(dir + "/comparison.csv", rows);
    print_comparison_verdict(std::cout, rows, p.specimen.target_half_width);
    {
      PlotBatch plots;
      run_plot("plot_comparison.py",
               {dir + "/rigid", dir + "/elastic", "--output-dir", dir});
      // The grains in the deformed frame at the peak of the largest
      // amplitude; without the pictures the runs wrote no peak files to draw.
      if (p.snapshots)
        {
          const std::string elastic =
            p.specimen.specimens > 1 ? specimen_directory(dir + "/elastic", 0) :
                                       dir + "/elastic";
          const std::string peak =
            amplitude_directory(elastic, p.cyclic.amplitudes.size() - 1);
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
