// `demfem run` and `demfem restart`: one amplitude of the triaxial protocol
// with checkpoints, and its continuation from one.

#include <cases/atomic_file.h>
#ifdef DEMFEM_WITH_COUPLING
#  include <cases/elastic_boundary.h>
#endif
#include <cases/run_support.h>
#include <cases/triaxial.h>
#include <dem/exceptions.h>
#include <dem/hdf5_io.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

namespace cases
{
  namespace
  {
    /// Set by SIGINT/SIGTERM; the run writes a checkpoint and stops.
    std::atomic<int> stop_signal{0};

    extern "C" void
    on_stop_signal(const int signal)
    {
      stop_signal = signal;
    }

    std::string
    format(const double value)
    {
      std::ostringstream s;
      s.precision(6);
      s << value;
      return s.str();
    }

    constexpr std::size_t row_size = 22;

    void
    push_row(std::vector<double> &out, const HistoryRow &r)
    {
      out.insert(out.end(),
                 {r.time,
                  static_cast<double>(r.phase),
                  r.top_displacement,
                  r.axial_strain,
                  r.axial_stress,
                  r.lateral_strain,
                  r.volumetric_strain,
                  r.confining_stress,
                  r.deviator_stress,
                  r.top_axial_stress,
                  r.bottom_grain_stress,
                  r.shear_strain,
                  r.shear_stress,
                  r.love_mean_stress,
                  r.love_deviator_stress,
                  r.kinetic_energy,
                  r.elastic_energy,
                  r.boundary_energy,
                  r.dissipated_work,
                  r.unbalanced_force_ratio,
                  r.width,
                  r.height});
    }

    HistoryRow
    row_at(const std::vector<double> &v, const std::size_t k)
    {
      const double *x = v.data() + row_size * k;
      HistoryRow    r;
      r.time                   = x[0];
      r.phase                  = static_cast<Phase>(static_cast<int>(x[1]));
      r.top_displacement       = x[2];
      r.axial_strain           = x[3];
      r.axial_stress           = x[4];
      r.lateral_strain         = x[5];
      r.volumetric_strain      = x[6];
      r.confining_stress       = x[7];
      r.deviator_stress        = x[8];
      r.top_axial_stress       = x[9];
      r.bottom_grain_stress    = x[10];
      r.shear_strain           = x[11];
      r.shear_stress           = x[12];
      r.love_mean_stress       = x[13];
      r.love_deviator_stress   = x[14];
      r.kinetic_energy         = x[15];
      r.elastic_energy         = x[16];
      r.boundary_energy        = x[17];
      r.dissipated_work        = x[18];
      r.unbalanced_force_ratio = x[19];
      r.width                  = x[20];
      r.height                 = x[21];
      return r;
    }

    /// Everything of a run that its continuation needs (doc/design.md §3).
    dem::Checkpoint
    make_checkpoint(const SpecimenState &state, const TriaxialParameters &p)
    {
      dem::Checkpoint c;
      c.state                 = state.system.save_state();
      c.strings["format"]     = "demfem triaxial run 1";
      c.strings["parameters"] = p.parameters_text;
      c.strings["boundary"]   = state.boundary->name();
      const RunCursor &k      = state.cursor;
      c.reals["run"]          = {state.reference_width,
                                 state.reference_height,
                                 state.reference_top,
                                 state.input_work,
                                 state.initial_energy,
                                 state.consolidation_time,
                                 k.phase_start,
                                 k.next_sample,
                                 k.amplitude,
                                 state.system.get_velocity_damping(),
                                 static_cast<double>(k.snapshots)};
      c.integers["run"]       = {static_cast<std::uint64_t>(k.phase),
                                 k.cycling,
                                 k.taken_over,
                                 k.peak_taken,
                                 k.done,
                                 k.frame_fitted};
      std::vector<double> rows;
      rows.reserve(row_size * state.history.size());
      for (const HistoryRow &r : state.history)
        push_row(rows, r);
      c.reals["history"] = rows;
      state.boundary->save(c);
      return c;
    }

    /// Writes checkpoints at the intervals of the parameters, and a last one
    /// when a stop signal arrived (then throws Interrupted) or at the stop
    /// time (then throws Stopped). A run that starts at or after the stop
    /// time, the restart from that checkpoint, runs to the end.
    class Checkpointer
    {
    public:
      Checkpointer(const TriaxialParameters &p,
                   std::string               path,
                   const double              start_time)
        : parameters(p)
        , file(std::move(path))
        , next_time(p.checkpoint_interval)
        , stop_pending(p.stop_time > 0 && start_time < p.stop_time)
        , last_wall(std::chrono::steady_clock::now())
      {}

      void
      operator()(const SpecimenState &state)
      {
        const double t   = state.system.time();
        bool         due = false;
        if (parameters.checkpoint_interval > 0 && t >= next_time)
          {
            due = true;
            while (next_time <= t)
              next_time += parameters.checkpoint_interval;
          }
        if (parameters.checkpoint_wall_interval > 0 &&
            state.system.step_count() % 256 == 0)
          {
            const auto now = std::chrono::steady_clock::now();
            if (std::chrono::duration<double>(now - last_wall).count() >=
                parameters.checkpoint_wall_interval)
              {
                due       = true;
                last_wall = now;
              }
          }
        const int  signal = stop_signal.load();
        const bool stop   = stop_pending && t >= parameters.stop_time;
        if (due || signal != 0 || stop)
          dem::write_checkpoint(file, make_checkpoint(state, parameters));
        if (signal != 0)
          throw Interrupted(
            std::string(signal == SIGINT ? "SIGINT" : "SIGTERM") +
            " at t = " + format(t) + " s; a checkpoint is in " + file +
            "; continue with: demfem restart " + file);
        if (stop)
          throw Stopped(
            "run: stopped at t = " + format(t) + " s (output/stop time = " +
            format(parameters.stop_time) + " s); a checkpoint is in " + file +
            "; continue with: demfem restart " + file);
      }

    private:
      TriaxialParameters                    parameters;
      std::string                           file;
      double                                next_time;
      bool                                  stop_pending;
      std::chrono::steady_clock::time_point last_wall;
    };

    /// The run from wherever its cursor stands to its outputs.
    void
    continue_run(SpecimenState &state, const TriaxialParameters &p)
    {
      const std::string &dir = p.output_directory;
      if (!state.cursor.cycling)
        {
          try
            {
              settle_and_consolidate(state, p, dir);
            }
          catch (const dem::Error &)
            {
              // Keep what was measured, for the diagnosis.
              write_history(dir + "/history.csv", state.history);
              throw;
            }
          std::cout << "run: consolidated at t = "
                    << format(state.system.time())
                    << " s, L0 = " << format(state.reference_width)
                    << " m, h0 = " << format(state.reference_height) << " m"
                    << std::endl;
        }
      const double amplitude =
        state.cursor.cycling ? state.cursor.amplitude : p.cyclic.amplitude;
      const CyclicResult r = run_cyclic(state, amplitude, p, dir);
      // The run is complete: its checkpoints have served.
      const std::string checkpoint = dir + "/checkpoint.h5";
      std::remove(checkpoint.c_str());
      std::remove(dem::previous_checkpoint_path(checkpoint).c_str());
      std::cout << "run: s0 = " << format(r.amplitude)
                << " m: strain amplitude "
                << format(r.backbone.strain_amplitude) << ", stress amplitude "
                << format(r.backbone.stress_amplitude) << " Pa, damping ratio "
                << format(r.backbone.damping_ratio) << "; results in " << dir
                << std::endl;
    }
  } // namespace


  void
  install_signal_handlers()
  {
    std::signal(SIGINT, on_stop_signal);
    std::signal(SIGTERM, on_stop_signal);
  }


  void
  run_triaxial(const TriaxialParameters &p)
  {
    SpecimenState state = build_specimen(p);
    prepare_output_directory(p.output_directory);
    std::cout << "run: " << state.system.particles().size()
              << " particles, time step " << format(state.system.time_step())
              << " s (stable "
              << format(state.system.time_step_limits().stable()) << " s), "
              << p.boundary.boundary << " boundary" << std::endl;
    state.after_step = Checkpointer(p,
                                    p.output_directory + "/checkpoint.h5",
                                    state.system.time());
    continue_run(state, p);
  }


  void
  restart_triaxial(const std::string &checkpoint_path)
  {
    const dem::Checkpoint c = dem::read_latest_checkpoint(checkpoint_path);
    const auto            format_entry = c.strings.find("format");
    if (format_entry == c.strings.end() ||
        format_entry->second != "demfem triaxial run 1")
      throw dem::Error(
        checkpoint_path + ": not a checkpoint of demfem run (format '" +
        (format_entry == c.strings.end() ? std::string() :
                                           format_entry->second) +
        "')");
    // The parameters the run used, read back through the normal reader.
    const std::string prm_file = checkpoint_path + ".parameters.prm";
    {
      std::ofstream out(prm_file);
      out << c.strings.at("parameters");
      if (!out)
        throw dem::Error("cannot write '" + prm_file + "'");
    }
    TriaxialParameters p;
    try
      {
        p = read_triaxial_parameters(prm_file, false);
      }
    catch (...)
      {
        std::remove(prm_file.c_str());
        throw;
      }
    std::remove(prm_file.c_str());

    const std::vector<double>        &run     = c.reals.at("run");
    const std::vector<std::uint64_t> &counter = c.integers.at("run");
    if (run.size() != 11 || counter.size() != 6)
      throw dem::Error(checkpoint_path + ": the run record is malformed");
    RunCursor cursor;
    cursor.phase        = static_cast<Phase>(counter[0]);
    cursor.cycling      = counter[1] != 0;
    cursor.taken_over   = counter[2] != 0;
    cursor.peak_taken   = counter[3] != 0;
    cursor.done         = counter[4] != 0;
    cursor.frame_fitted = counter[5] != 0;
    cursor.phase_start  = run[6];
    cursor.next_sample  = run[7];
    cursor.amplitude    = run[8];
    cursor.snapshots    = static_cast<std::uint64_t>(run[10]);

    // The specimen as the run built it, then in the state saved.
    SpecimenState state             = build_specimen(p);
    bool          boundary_restored = false;
#ifdef DEMFEM_WITH_COUPLING
    if (cursor.frame_fitted)
      {
        const std::array<double, 2> frame =
          ElasticBoundary::saved_frame_size(c);
        auto boundary =
          std::make_unique<ElasticBoundary>(p, frame[0], frame[1]);
        // The frame in its saved, deformed state first: the grains press
        // into the deformed faces, not into the undeformed ones. The saved
        // overlaps are the run's own (restore_state below puts the walls
        // exactly where they were), so the initial-overlap check of a new
        // specimen does not apply.
        boundary->restore(c);
        dem::SystemParameters restored     = p.system;
        restored.initial_overlap_tolerance = 0.5;
        dem::System system(c.state.particles,
                           p.materials,
                           boundary->walls(),
                           restored);
        state.system      = std::move(system);
        state.boundary    = std::move(boundary);
        boundary_restored = true;
      }
#endif

    state.system.restore_state(c.state);
    state.system.set_velocity_damping(run[9]);
    if (!boundary_restored)
      state.boundary->restore(c);
    state.cursor                    = cursor;
    state.reference_width           = run[0];
    state.reference_height          = run[1];
    state.reference_top             = run[2];
    state.input_work                = run[3];
    state.initial_energy            = run[4];
    state.consolidation_time        = run[5];
    const std::vector<double> &rows = c.reals.at("history");
    if (rows.size() % row_size != 0)
      throw dem::Error(checkpoint_path + ": the history is malformed");
    for (std::size_t k = 0; k < rows.size() / row_size; ++k)
      state.history.push_back(row_at(rows, k));

    prepare_output_directory(p.output_directory);
    std::cout << "restart: t = " << format(state.system.time()) << " s, phase "
              << phase_name(cursor.phase)
              << (cursor.phase == Phase::consolidate && cursor.frame_fitted ?
                    " (against the elastic frame)" :
                    "")
              << ", " << state.system.particles().size()
              << " particles; results in " << p.output_directory << std::endl;
    state.after_step = Checkpointer(p,
                                    p.output_directory + "/checkpoint.h5",
                                    state.system.time());
    continue_run(state, p);
  }
} // namespace cases
