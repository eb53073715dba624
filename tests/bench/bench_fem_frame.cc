// Benchmark of the elastic frame (doc/design.md §2.7): the one-off cost of
// building it (mesh, DOFs, mass and stiffness matrices, boundary loads),
// the first step (effective matrix and its factorisation), a Newmark step
// in displacement control, the assembly of ~200 point loads (and, with
// springs > 0, that many implicit contact springs: the Woodbury update of
// the step) and the polylines the DEM reads every step. Prints medians of
// repetitions.
//
//   bench_fem_frame [key=value ...]
//   keys: d (disk diameter, 2e-3), r (inner element length, 1e-3),
//         L (20 d), h (40 d), t_p (1e-2), t_m (1e-3), grading (platen
//         row ratio, 1), degree (2),
//         E_p (200e9), nu_p (0.3), rho_p (7850), E_m (1.4e6), nu_m (0.49),
//         rho_m (930), dt (1e-6), loads (200), springs (0), steps (200),
//         repetitions (5), overlap (1: ElasticBodyParameters::
//         overlap_solves; 0 solves every step whole)
//   mpirun -np 2 bench_fem_frame runs the frame on two ranks.

#include <deal.II/base/mpi.h>

#include <fem/elastic_frame.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <iomanip>
#include <iostream>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace
{
  using Clock = std::chrono::steady_clock;

  double
  seconds_since(const Clock::time_point start)
  {
    return std::chrono::duration<double>(Clock::now() - start).count();
  }

  double
  median(std::vector<double> values)
  {
    std::sort(values.begin(), values.end());
    const std::size_t n = values.size();
    return n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
  }

  std::map<std::string, double>
  parse(int argc, char **argv)
  {
    std::map<std::string, double> options = {{"d", 2e-3},
                                             {"r", 1e-3},
                                             {"t_p", 1e-2},
                                             {"t_m", 1e-3},
                                             {"grading", 1},
                                             {"degree", 2},
                                             {"E_p", 200e9},
                                             {"nu_p", 0.3},
                                             {"rho_p", 7850},
                                             {"E_m", 1.4e6},
                                             {"nu_m", 0.49},
                                             {"rho_m", 930},
                                             {"dt", 1e-6},
                                             {"loads", 200},
                                             {"springs", 0},
                                             {"steps", 200},
                                             {"repetitions", 5},
                                             {"overlap", 1},
                                             {"condensed", 0}};
    for (int i = 1; i < argc; ++i)
      {
        const std::string arg = argv[i];
        const auto        eq  = arg.find('=');
        if (eq == std::string::npos)
          throw std::invalid_argument("expected key=value, got '" + arg + "'");
        const std::string key = arg.substr(0, eq);
        if (!options.count(key) && key != "L" && key != "h")
          throw std::invalid_argument("unknown key '" + key + "'");
        options[key] = std::stod(arg.substr(eq + 1));
      }
    if (!options.count("L"))
      options["L"] = 20. * options["d"];
    if (!options.count("h"))
      options["h"] = 40. * options["d"];
    return options;
  }

  // ~n forces spread over the four faces at fixed pseudo-random places, as
  // the DEM would add them after a sub-step window, and the first
  // @p n_springs of them also as implicit contact springs along the face
  // normal (the coupling's default, doc/design.md §2.8).
  void
  add_grain_loads(fem::ElasticFrame                     &frame,
                  const std::vector<fem::FramePolyline> &polylines,
                  const unsigned int                     n,
                  const unsigned int                     n_springs,
                  const unsigned int                     step)
  {
    frame.clear_point_loads();
    frame.clear_point_springs();
    for (unsigned int i = 0; i < std::max(n, n_springs); ++i)
      {
        const unsigned int face       = i % 4;
        const unsigned int n_segments = polylines[face].n_segments();
        const unsigned int segment    = (7919u * i + 13u * step) % n_segments;
        const double       t          = std::fmod(0.618034 * (i + 1), 1.);
        if (i < n)
          frame.add_point_load(static_cast<fem::FrameFace>(face),
                               segment,
                               t,
                               {{0.1 * std::sin(i), -1. - 0.1 * std::cos(i)}});
        if (i < n_springs)
          {
            const auto  &a = polylines[face].reference_positions[segment];
            const auto  &b = polylines[face].reference_positions[segment + 1];
            const double length = std::hypot(b[0] - a[0], b[1] - a[1]);
            frame.add_point_spring(static_cast<fem::FrameFace>(face),
                                   segment,
                                   t,
                                   {{-(b[1] - a[1]) / length,
                                     (b[0] - a[0]) / length}},
                                   1e6,
                                   1.,
                                   0.,
                                   0.,
                                   fem::PointInterpolation::segment);
          }
      }
  }
} // namespace

int
main(int argc, char **argv)
{
  try
    {
      dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
      const bool                               root =
        dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0;
      auto o = parse(argc, argv);

      fem::FrameParameters prm;
      prm.width                    = o["L"];
      prm.height                   = o["h"];
      prm.platen_thickness         = o["t_p"];
      prm.membrane_thickness       = o["t_m"];
      prm.platen_grading           = o["grading"];
      prm.overlap_solves           = o["overlap"] != 0.;
      prm.condensed_platens        = o["condensed"] != 0.;
      prm.max_inner_element_length = o["r"];
      prm.degree                   = static_cast<unsigned int>(o["degree"]);
      prm.platen                   = {o["E_p"], o["nu_p"], o["rho_p"]};
      prm.membrane                 = {o["E_m"], o["nu_m"], o["rho_m"]};
      const unsigned int repetitions =
        static_cast<unsigned int>(o["repetitions"]);
      const unsigned int n_steps   = static_cast<unsigned int>(o["steps"]);
      const unsigned int n_loads   = static_cast<unsigned int>(o["loads"]);
      const unsigned int n_springs = static_cast<unsigned int>(o["springs"]);
      const double       dt        = o["dt"];

      std::vector<double> t_setup, t_first, t_step, t_return, t_loads,
        t_polylines;
      unsigned long n_dofs      = 0;
      unsigned int  n_condensed = 0;
      double        element     = 0.;
      for (unsigned int rep = 0; rep < repetitions; ++rep)
        {
          MPI_Barrier(MPI_COMM_WORLD);
          auto              start = Clock::now();
          fem::ElasticFrame frame(prm, MPI_COMM_WORLD);
          t_setup.push_back(seconds_since(start));
          n_dofs      = frame.n_dofs();
          n_condensed = frame.n_condensed_dofs();
          element     = frame.inner_element_length();
          frame.set_cell_pressure(1e5);
          frame.switch_top_to_displacement_control();

          std::vector<fem::FramePolyline> polylines;
          for (unsigned int face = 0; face < 4; ++face)
            polylines.push_back(
              frame.inner_face_polyline(static_cast<fem::FrameFace>(face)));

          // The first step assembles A = K + 4M/Δt² and factorises it (with
          // springs: and the compliance on the polyline DOFs).
          add_grain_loads(frame, polylines, n_loads, n_springs, 0);
          MPI_Barrier(MPI_COMM_WORLD);
          start = Clock::now();
          frame.advance(dt);
          t_first.push_back(seconds_since(start));

          std::vector<double> steps, returns, loads, lines;
          for (unsigned int n = 0; n < n_steps; ++n)
            {
              start = Clock::now();
              add_grain_loads(frame, polylines, n_loads, n_springs, n);
              loads.push_back(seconds_since(start));

              // The step whole: advance() may leave its second solve to
              // the worker thread (ElasticBodyParameters::overlap_solves).
              start = Clock::now();
              frame.set_top_displacement(-1e-8 * n);
              frame.advance(dt);
              returns.push_back(seconds_since(start));
              frame.finish_step();
              steps.push_back(seconds_since(start));

              start = Clock::now();
              for (unsigned int face = 0; face < 4; ++face)
                polylines[face] =
                  frame.inner_face_polyline(static_cast<fem::FrameFace>(face));
              lines.push_back(seconds_since(start));
            }
          if (frame.n_factorizations() != 1)
            throw std::runtime_error("the frame refactorised during the steps");
          t_step.push_back(median(steps));
          t_return.push_back(median(returns));
          t_loads.push_back(median(loads));
          t_polylines.push_back(median(lines));
        }

      if (root)
        {
          std::cout << std::setprecision(3)
                    << "bench_fem_frame: L = " << prm.width
                    << " m, h = " << prm.height
                    << " m, t_p = " << prm.platen_thickness
                    << " m, t_m = " << prm.membrane_thickness
                    << " m, inner element " << element << " m, Q" << prm.degree
                    << ", " << n_dofs << " DOFs (" << n_condensed
                    << " condensed), "
                    << dealii::Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD)
                    << " rank(s)\n"
                    << "medians of " << repetitions << " repetitions ("
                    << n_steps << " steps each, " << n_loads << " point loads, "
                    << n_springs << " springs):\n";
          const auto row = [](const std::string &what,
                              const double       value,
                              const std::string &unit) {
            std::cout << "  " << std::left << std::setw(44) << what << value
                      << ' ' << unit << '\n';
          };
          row("setup (mesh, DOFs, M, K, boundary loads)",
              1e3 * median(t_setup),
              "ms");
          row("first step (A = K + 4M/dt^2, factorise)",
              1e3 * median(t_first),
              "ms");
          row("Newmark step", 1e3 * median(t_step), "ms");
          row("  of it until advance() returns", 1e3 * median(t_return), "ms");
          row(std::to_string(n_loads) + " point loads, " +
                std::to_string(n_springs) + " springs (clear + add)",
              1e6 * median(t_loads),
              "us");
          row("four inner-face polylines", 1e6 * median(t_polylines), "us");
        }
    }
  catch (std::exception &exc)
    {
      std::cerr << "----------------------------------------------------\n"
                << "bench_fem_frame: " << exc.what() << '\n'
                << "----------------------------------------------------\n";
      return 1;
    }
  return 0;
}
