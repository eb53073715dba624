#include <cases/analysis.h>
#include <cases/build_info.h>
#include <cases/ensemble_statistics.h>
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

// The amplitude sweep: one consolidated specimen (or an ensemble of them,
// doc/design.md §2.11), its cyclic runs spread over MPI ranks and threads,
// the backbone gathered and fitted (doc/design.md §2.6 item 7, §2.9).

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


  std::string
  specimen_directory(const std::string &sweep, const std::size_t s)
  {
    std::ostringstream name;
    name << sweep << "/specimen_" << std::setw(2) << std::setfill('0') << s + 1;
    return name.str();
  }


  namespace
  {
    /// The files of a single-specimen sweep in p.output_directory:
    /// parameters.prm, backbone.csv, model.json and the plots.
    void
    write_sweep_results(const TriaxialParameters         &p,
                        const std::vector<BackbonePoint> &backbone)
    {
      const std::string &dir = p.output_directory;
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
      for (std::size_t k = 0; k < backbone.size(); ++k)
        runs.push_back(amplitude_directory(dir, k));
      runs.push_back("--output");
      runs.push_back(dir + "/loops.png");
      run_plot("plot_loops.py", runs);
    }


    /// The files write_sweep_results wrote, once its plots are drawn.
    void
    say_sweep_results(const std::string &dir)
    {
      say("sweep: results in " + dir +
          written_files(dir,
                        {"backbone.csv",
                         "model.json",
                         "backbone.png",
                         "modulus_reduction.png",
                         "damping.png",
                         "loops.png"}));
    }


    /// The ensemble's files in the sweep directory (doc/design.md §2.11):
    /// backbone.csv of the means, backbone_ensemble.csv, model.json of the
    /// means with bootstrap intervals over specimens.
    void
    write_ensemble_results(const TriaxialParameters &p,
                           const SweepResult        &result,
                           const EnsembleBackbone   &ensemble)
    {
      const std::string &dir = p.output_directory;
      write_parameters(dir, p);
      write_backbone_csv(dir + "/backbone.csv", ensemble.mean);
      write_backbone_ensemble_csv(dir + "/backbone_ensemble.csv",
                                  ensemble.summary);
      try
        {
          const HardinDrnevichModel model = fit_hardin_drnevich(ensemble.mean);
          const ModelIntervals      intervals =
            bootstrap_model_intervals(result.specimens, 1000, p.specimen.seed);
          write_model_json(dir + "/model.json", model, [&](io::JsonWriter &j) {
            j.begin_object("confidence_intervals");
            for (const auto &[name, interval] : intervals.parameters)
              j.numbers(name, {interval.low, interval.high});
            j.end_object();
            j.inline_object("bootstrap")
              .integer("n_specimens", intervals.n_specimens)
              .integer("n_resamples", intervals.n_resamples)
              .integer("n_fitted", intervals.parameters[0].second.n_estimates)
              .integer("seed", intervals.seed)
              .number("level", 0.95)
              .end_object();
          });
          say("sweep: Hardin-Drnevich fit of the means of " +
              std::to_string(result.specimens.size()) +
              " specimens: E_max = " + short_number(model.initial_modulus) +
              " Pa (95 % bootstrap interval " +
              short_number(intervals.parameters[0].second.low) + " .. " +
              short_number(intervals.parameters[0].second.high) +
              "), D_max = " + short_number(model.max_damping_ratio));
          if (!model.valid)
            say("sweep: the fit of the means is not valid (model.json "
                "\"valid\": false): " +
                model.reason);
          run_plot("plot_backbone.py", {dir, "--output-dir", dir});
        }
      catch (const dem::Error &e)
        {
          say(std::string("sweep: no model fitted to the means: ") + e.what());
        }
    }


    /// The files write_ensemble_results wrote, once its plots are drawn.
    void
    say_ensemble_results(const std::string &dir)
    {
      say("sweep: ensemble results in " + dir +
          written_files(dir,
                        {"backbone.csv",
                         "backbone_ensemble.csv",
                         "model.json",
                         "backbone.png",
                         "modulus_reduction.png",
                         "damping.png",
                         "volumetric_strain.png"}) +
          "; each specimen in specimen_NN/");
    }


    /// The ranks of MPI_COMM_WORLD that share this rank's node (its
    /// shared-memory communicator).
    unsigned
    ranks_on_this_node()
    {
      MPI_Comm node;
      MPI_Comm_split_type(
        MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, 0, MPI_INFO_NULL, &node);
      int n = 1;
      MPI_Comm_size(node, &n);
      MPI_Comm_free(&node);
      return static_cast<unsigned>(std::max(1, n));
    }
  } // namespace


  std::vector<BackbonePoint>
  run_sweep(const TriaxialParameters &p)
  {
    return run_ensemble_sweep(p).backbone;
  }


  SweepResult
  run_ensemble_sweep(const TriaxialParameters &p)
  {
    int rank = 0, size = 1;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &size);
    const std::string          dir        = p.output_directory;
    const std::vector<double> &amplitudes = p.cyclic.amplitudes;
    const std::size_t          n_specimens =
      std::max<std::size_t>(1, p.specimen.specimens);
    const std::size_t n_amplitudes = amplitudes.size();
    const std::size_t n_runs       = n_specimens * n_amplitudes;
    // Specimen s: seed + s, in its own folder when there are several.
    std::vector<TriaxialParameters> specimen(n_specimens);
    for (std::size_t s = 0; s < n_specimens; ++s)
      {
        specimen[s] = specimen_parameters(p, static_cast<unsigned int>(s));
        specimen[s].output_directory =
          n_specimens == 1 ? dir : specimen_directory(dir, s);
      }
    // Which rank runs run j = s n_amplitudes + k (doc/design.md §2.11):
    // with at least as many specimens as ranks, whole specimens go round
    // the ranks, so that each is consolidated once and a rank holds one
    // specimen at a time; with fewer, the runs go round (j mod size), and
    // every rank that needs a specimen consolidates it (deterministic, so
    // the states are identical). The rank of a specimen's first run writes
    // its consolidation.
    const bool by_specimen = n_specimens >= static_cast<std::size_t>(size);
    auto       rank_of     = [&](const std::size_t j) {
      return static_cast<int>((by_specimen ? j / n_amplitudes : j) % size);
    };
    std::vector<std::size_t> mine;
    for (std::size_t j = 0; j < n_runs; ++j)
      if (rank_of(j) == rank)
        mine.push_back(j);
    auto writes = [&](const std::size_t s) {
      return rank_of(s * n_amplitudes) == rank;
    };
    if (rank == 0)
      {
        io::prepare_output_directory(dir);
        for (const TriaxialParameters &sp : specimen)
          {
            if (n_specimens > 1)
              io::prepare_output_directory(sp.output_directory);
            io::prepare_output_directory(sp.output_directory +
                                         "/consolidation");
          }
      }
    MPI_Barrier(MPI_COMM_WORLD);

    // The cores of this node are shared among its ranks, and a rank bound
    // to fewer (mpirun binds each of two ranks to one core) has only
    // those: mpirun -np 2 on two cores runs one rigid run at a time per
    // rank, not two on one core, which would double each run's
    // wall_seconds.
    const unsigned cores =
      std::max(1u,
               std::min<unsigned>(omp_get_num_procs(),
                                  std::thread::hardware_concurrency() /
                                    ranks_on_this_node()));
    // The elastic frame's FE objects (Trilinos, deal.II) are not safe to
    // run side by side in threads: an elastic sweep runs its amplitudes one
    // after the other in each rank (mpirun spreads them over ranks).
    const unsigned requested =
      p.boundary.boundary == "elastic" ?
        1u :
        (p.cyclic.parallel_runs > 0 ? p.cyclic.parallel_runs : cores);
    std::vector<CyclicResult>       results(n_runs);
    std::vector<std::exception_ptr> errors(n_runs);
    // This rank's runs specimen by specimen: consolidated when its first
    // run is due, released after its last, the runs of one specimen by a
    // pool of threads.
    for (std::size_t first = 0; first < mine.size();)
      {
        const std::size_t s    = mine[first] / n_amplitudes;
        std::size_t       last = first;
        while (last < mine.size() && mine[last] / n_amplitudes == s)
          ++last;
        // The specimen's pictures and loops, drawn when its runs are done.
        PlotBatch     pictures;
        SpecimenState state = build_specimen(specimen[s]);
        // Rank 0's first specimen is specimen 0 (rank_of(0) = 0): its size
        // and time step describe the sweep.
        if (rank == 0 && s == 0)
          say("sweep: " +
              (n_specimens > 1 ?
                 std::to_string(n_specimens) + " specimens (seeds " +
                   std::to_string(p.specimen.seed) + " .. " +
                   std::to_string(p.specimen.seed + n_specimens - 1) +
                   "), the first with " :
                 std::string()) +
              std::to_string(state.system.particles().size()) + " particles, " +
              std::to_string(n_amplitudes) + " amplitudes, " +
              std::to_string(size) + " rank(s), time step " +
              short_number(state.system.time_step()) + " s");
        const std::string consolidation =
          specimen[s].output_directory + "/consolidation";
        settle_and_consolidate(state,
                               specimen[s],
                               writes(s) ? consolidation : std::string());
        if (writes(s))
          {
            write_history(consolidation + "/history.csv", state.history);
            say(std::string("sweep: ") +
                (n_specimens > 1 ? "specimen " + std::to_string(s + 1) + " " :
                                   "") +
                "consolidated at t = " + short_number(state.system.time()) +
                " s, h0 = " + short_number(state.reference_height) + " m");
          }
        const unsigned n_threads = std::max<unsigned>(
          1,
          std::min<unsigned>(requested, static_cast<unsigned>(last - first)));
        std::size_t next = first;
        std::mutex  queue;
        auto        worker = [&]() {
          const PlotBatch::Join join(&pictures);
          // Parallel runs share the cores: one OpenMP thread each.
          if (n_threads > 1)
            omp_set_num_threads(1);
          while (true)
            {
              std::size_t j;
              {
                std::lock_guard<std::mutex> lock(queue);
                if (next == last)
                  return;
                j = mine[next++];
              }
              const std::size_t k = j % n_amplitudes;
              try
                {
                  const std::string run_dir =
                    amplitude_directory(specimen[s].output_directory, k);
                  io::prepare_output_directory(run_dir);
                  results[j] =
                    run_cyclic(state, amplitudes[k], specimen[s], run_dir);
                  say(std::string("sweep: ") +
                      (n_specimens > 1 ?
                                "specimen " + std::to_string(s + 1) + ", " :
                                "") +
                      "s0 = " + short_number(amplitudes[k]) +
                      " m: strain amplitude " +
                      short_number(results[j].backbone.strain_amplitude) +
                      ", stress amplitude " +
                      short_number(results[j].backbone.stress_amplitude) +
                      " Pa, D = " +
                      short_number(results[j].backbone.damping_ratio) + " (" +
                      short_number(results[j].wall_seconds) + " s)");
                }
              catch (...)
                {
                  errors[j] = std::current_exception();
                }
            }
        };
        std::vector<std::thread> pool;
        for (unsigned t = 1; t < n_threads; ++t)
          pool.emplace_back(worker);
        worker();
        for (std::thread &t : pool)
          t.join();
        first = last;
      }
    for (const std::exception_ptr &e : errors)
      if (e)
        std::rethrow_exception(e);

    // Gather the backbones on every rank: each point is packed by its field
    // table on the rank that ran it and is zero on the others.
    const std::size_t   n_values = io::packed_size<BackbonePoint>();
    std::vector<double> values(n_values * n_runs, 0.0);
    for (const std::size_t j : mine)
      {
        std::vector<double> row;
        io::pack(results[j].backbone, row);
        std::copy(row.begin(), row.end(), values.begin() + n_values * j);
      }
    MPI_Allreduce(MPI_IN_PLACE,
                  values.data(),
                  static_cast<int>(values.size()),
                  MPI_DOUBLE,
                  MPI_SUM,
                  MPI_COMM_WORLD);
    SweepResult result;
    result.specimens.assign(n_specimens,
                            std::vector<BackbonePoint>(n_amplitudes));
    for (std::size_t j = 0; j < n_runs; ++j)
      io::unpack(values.data() + n_values * j,
                 result.specimens[j / n_amplitudes][j % n_amplitudes]);

    if (n_specimens == 1)
      {
        result.backbone = result.specimens[0];
        if (rank == 0)
          {
            {
              PlotBatch plots;
              write_sweep_results(p, result.backbone);
            }
            say_sweep_results(p.output_directory);
          }
        return result;
      }
    const EnsembleBackbone ensemble = ensemble_backbone(result.specimens);
    result.backbone                 = ensemble.mean;
    if (rank == 0)
      {
        {
          PlotBatch plots;
          for (std::size_t s = 0; s < n_specimens; ++s)
            write_sweep_results(specimen[s], result.specimens[s]);
          write_ensemble_results(p, result, ensemble);
        }
        for (std::size_t s = 0; s < n_specimens; ++s)
          say_sweep_results(specimen[s].output_directory);
        say_ensemble_results(p.output_directory);
      }
    return result;
  }
} // namespace cases
