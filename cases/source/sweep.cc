#include <cases/analysis.h>
#include <cases/build_info.h>
#include <cases/run_support.h>
#include <cases/triaxial.h>

#include "triaxial_outputs.h"
#include <io/atomic_file.h>
#include <io/fields.h>
#include <io/json_writer.h>
#include <mpi.h>
#include <omp.h>

#include <algorithm>
#include <exception>
#include <iomanip>
#include <mutex>
#include <sstream>
#include <thread>

// The amplitude sweep: one consolidated specimen, its cyclic runs spread over
// MPI ranks and threads, the backbone gathered and fitted (doc/design.md §2.6,
// §2.9).

namespace cases
{
  std::string
  amplitude_directory(const std::string &sweep, const std::size_t k)
  {
    std::ostringstream name;
    name << sweep << "/amplitude_" << std::setw(2) << std::setfill('0')
         << k + 1;
    return name.str();
  }


  std::vector<BackbonePoint>
  run_sweep(const TriaxialParameters &p)
  {
    int rank = 0, size = 1;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &size);
    const std::string dir   = p.output_directory;
    SpecimenState     state = build_specimen(p);
    if (rank == 0)
      {
        io::prepare_output_directory(dir);
        io::prepare_output_directory(dir + "/consolidation");
        say("sweep: " + std::to_string(state.system.particles().size()) +
            " particles, " + std::to_string(p.cyclic.amplitudes.size()) +
            " amplitudes, " + std::to_string(size) + " rank(s), time step " +
            short_number(state.system.time_step()) + " s");
      }
    MPI_Barrier(MPI_COMM_WORLD);
    // Every rank consolidates the same specimen (deterministic, so the
    // states are identical); rank 0 writes its outputs.
    settle_and_consolidate(state,
                           p,
                           rank == 0 ? dir + "/consolidation" : std::string());
    if (rank == 0)
      {
        write_history(dir + "/consolidation/history.csv", state.history);
        say("sweep: consolidated at t = " + short_number(state.system.time()) +
            " s, h0 = " + short_number(state.reference_height) + " m");
      }

    // This rank's amplitudes, run by a pool of threads.
    const std::vector<double> &amplitudes = p.cyclic.amplitudes;
    std::vector<std::size_t>   mine;
    for (std::size_t k = 0; k < amplitudes.size(); ++k)
      if (static_cast<int>(k % size) == rank)
        mine.push_back(k);
    const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
    // The elastic frame's FE objects (Trilinos, deal.II) are not safe to
    // run side by side in threads: an elastic sweep runs its amplitudes one
    // after the other in each rank (mpirun spreads them over ranks).
    const unsigned requested =
      p.boundary.boundary == "elastic" ?
        1u :
        (p.cyclic.parallel_runs > 0 ? p.cyclic.parallel_runs : cores);
    const unsigned n_threads = std::max<unsigned>(
      1, std::min<unsigned>(requested, static_cast<unsigned>(mine.size())));
    std::vector<CyclicResult>       results(amplitudes.size());
    std::vector<std::exception_ptr> errors(amplitudes.size());
    std::size_t                     next = 0;
    std::mutex                      queue;
    auto                            worker = [&]() {
      // Parallel runs share the cores: one OpenMP thread each.
      if (n_threads > 1)
        omp_set_num_threads(1);
      while (true)
        {
          std::size_t k;
          {
            std::lock_guard<std::mutex> lock(queue);
            if (next == mine.size())
              return;
            k = mine[next++];
          }
          try
            {
              const std::string run_dir = amplitude_directory(dir, k);
              io::prepare_output_directory(run_dir);
              results[k] = run_cyclic(state, amplitudes[k], p, run_dir);
              say(
                "sweep: s0 = " + short_number(amplitudes[k]) +
                " m: strain amplitude " +
                short_number(results[k].backbone.strain_amplitude) +
                ", stress amplitude " +
                short_number(results[k].backbone.stress_amplitude) +
                " Pa, D = " + short_number(results[k].backbone.damping_ratio) +
                " (" + short_number(results[k].wall_seconds) + " s)");
            }
          catch (...)
            {
              errors[k] = std::current_exception();
            }
        }
    };
    std::vector<std::thread> pool;
    for (unsigned t = 1; t < n_threads; ++t)
      pool.emplace_back(worker);
    worker();
    for (std::thread &t : pool)
      t.join();
    for (const std::exception_ptr &e : errors)
      if (e)
        std::rethrow_exception(e);

    // Gather the backbone on every rank: each point is packed by its field
    // table on the rank that ran it and is zero on the others.
    const std::size_t   n_values = io::packed_size<BackbonePoint>();
    std::vector<double> values(n_values * amplitudes.size(), 0.0);
    for (const std::size_t k : mine)
      {
        std::vector<double> row;
        io::pack(results[k].backbone, row);
        std::copy(row.begin(), row.end(), values.begin() + n_values * k);
      }
    MPI_Allreduce(MPI_IN_PLACE,
                  values.data(),
                  static_cast<int>(values.size()),
                  MPI_DOUBLE,
                  MPI_SUM,
                  MPI_COMM_WORLD);
    std::vector<BackbonePoint> backbone(amplitudes.size());
    for (std::size_t k = 0; k < amplitudes.size(); ++k)
      io::unpack(values.data() + n_values * k, backbone[k]);

    if (rank == 0)
      {
        write_parameters(dir, p);
        write_backbone_csv(dir + "/backbone.csv", backbone);
        try
          {
            const HardinDrnevichModel model = fit_hardin_drnevich(backbone);
            write_model_json(dir + "/model.json", model);
            say("sweep: Hardin-Drnevich fit: E_max = " +
                short_number(model.initial_modulus) +
                " Pa, sigma_ult = " + short_number(model.ultimate_stress) +
                " Pa, G_max = " + short_number(model.initial_shear_modulus) +
                " Pa, gamma_r = " + short_number(model.reference_shear_strain) +
                ", D_max = " + short_number(model.max_damping_ratio) +
                ", R^2 = " + short_number(model.axial.r_squared));
            if (!model.valid)
              say("sweep: the fit is not valid (model.json \"valid\": "
                  "false): " +
                  model.reason);
            run_plot("plot_backbone.py", {dir, "--output-dir", dir});
          }
        catch (const dem::Error &e)
          {
            say(std::string("sweep: no model fitted: ") + e.what());
          }
        std::vector<std::string> runs;
        for (std::size_t k = 0; k < amplitudes.size(); ++k)
          runs.push_back(amplitude_directory(dir, k));
        runs.push_back("--output");
        runs.push_back(dir + "/loops.png");
        run_plot("plot_loops.py", runs);
        say("sweep: results in " + dir +
            written_files(dir,
                          {"backbone.csv",
                           "model.json",
                           "backbone.png",
                           "modulus_reduction.png",
                           "damping.png",
                           "loops.png"}));
      }
    return backbone;
  }
} // namespace cases
