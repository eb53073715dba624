// `demfem run` and `demfem restart`: one amplitude of the triaxial protocol
// with checkpoints, and its continuation from one.

#include <cases/elastic_boundary.h>
#include <cases/run_support.h>
#include <cases/triaxial.h>
#include <dem/exceptions.h>

#include <io/atomic_file.h>
#include <io/checkpoint.h>
#include <io/fields.h>
#include <io/history_table.h>
#include <io/snapshot_series.h>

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
    /// The run's part of a checkpoint, and its version.
    constexpr const char *checkpoint_format = "demfem triaxial run 2";

    /// Set by SIGINT/SIGTERM; the run writes a checkpoint and stops.
    std::atomic<int> stop_signal{0};

    extern "C" void
    on_stop_signal(const int signal)
    {
      stop_signal = signal;
    }


    /// Everything of a run that its continuation needs (doc/design.md §3).
    io::Checkpoint
    make_checkpoint(const SpecimenState &state, const TriaxialParameters &p)
    {
      io::Checkpoint c;
      c.state                   = state.system.save_state();
      io::StateGroup &run       = c.layers.group("run");
      run.strings["format"]     = checkpoint_format;
      run.strings["parameters"] = p.parameters_text;
      run.strings["boundary"]   = state.boundary->name();
      io::save_field(run,
                     "velocity_damping",
                     state.system.get_velocity_damping());
      io::save_fields(run, state);
      state.boundary->save(c.layers.group("boundary"));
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
          io::write_checkpoint(file, make_checkpoint(state, parameters));
        if (signal != 0)
          throw Interrupted(
            std::string(signal == SIGINT ? "SIGINT" : "SIGTERM") +
            " at t = " + short_number(t, 6) + " s; a checkpoint is in " + file +
            "; continue with: demfem restart " + file);
        if (stop)
          throw Stopped(
            "run: stopped at t = " + short_number(t, 6) +
            " s (output/stop time = " + short_number(parameters.stop_time, 6) +
            " s); a checkpoint is in " + file +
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
                    << short_number(state.system.time(), 6)
                    << " s, L0 = " << short_number(state.reference_width, 6)
                    << " m, h0 = " << short_number(state.reference_height, 6)
                    << " m" << std::endl;
        }
      const double amplitude =
        state.cursor.cycling ? state.cursor.amplitude : p.cyclic.amplitude;
      const CyclicResult r = run_cyclic(state, amplitude, p, dir);
      // The run is complete: its checkpoints have served.
      const std::string checkpoint = dir + "/checkpoint.h5";
      std::remove(checkpoint.c_str());
      std::remove(io::previous_checkpoint_path(checkpoint).c_str());
      std::cout << "run: s0 = " << short_number(r.amplitude, 6)
                << " m: strain amplitude "
                << short_number(r.backbone.strain_amplitude, 6)
                << ", stress amplitude "
                << short_number(r.backbone.stress_amplitude, 6)
                << " Pa, damping ratio "
                << short_number(r.backbone.damping_ratio, 6) << "; results in "
                << dir
                << written_files(dir,
                                 {"history.csv",
                                  "history.h5",
                                  "loops.csv",
                                  "lateral_profile.csv",
                                  "run.json",
                                  "parameters.prm",
                                  "loops.png",
                                  "specimen_consolidated.png",
                                  "specimen_peak.png",
                                  "particles.xdmf"})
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
    io::prepare_output_directory(p.output_directory);
    std::cout << "run: " << state.system.particles().size()
              << " particles, time step "
              << short_number(state.system.time_step(), 6) << " s (stable "
              << short_number(state.system.time_step_limits().stable(), 6)
              << " s, the " << state.system.time_step_limits().binding()
              << " limit binding), " << p.boundary.boundary << " boundary"
              << std::endl;
    state.after_step = Checkpointer(p,
                                    p.output_directory + "/checkpoint.h5",
                                    state.system.time());
    continue_run(state, p);
  }


  void
  restart_triaxial(const std::string &checkpoint_path)
  {
    const io::Checkpoint c = io::read_latest_checkpoint(checkpoint_path);
    const auto           run_entry = c.layers.groups.find("run");
    const std::string    found     = run_entry == c.layers.groups.end() ||
                                  !run_entry->second.strings.count("format") ?
                                       std::string() :
                                       run_entry->second.strings.at("format");
    if (found != checkpoint_format)
      throw dem::Error(checkpoint_path +
                       ": not a checkpoint of this version of demfem run "
                       "(format '" +
                       found + "', expected '" + checkpoint_format +
                       "'; checkpoints of earlier versions do not load)");
    const std::string     where = checkpoint_path;
    const io::StateGroup &run   = run_entry->second;
    // The parameters the run used, read back through the normal reader.
    const std::string prm_file = checkpoint_path + ".parameters.prm";
    {
      std::ofstream out(prm_file);
      out << run.string("parameters", where);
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

    RunCursor cursor;
    io::load_field(run, "cursor", cursor, where + ": run");

    // The specimen as the run built it, then in the state saved.
    SpecimenState state             = build_specimen(p);
    bool          boundary_restored = false;
    if (cursor.frame_fitted)
      {
        const io::StateGroup &saved =
          c.layers.group("boundary", where + ": checkpoint");
        const std::array<double, 2> frame =
          ElasticBoundary::saved_frame_size(saved);
        auto boundary =
          std::make_unique<ElasticBoundary>(p, frame[0], frame[1]);
        // The frame in its saved, deformed state first: the grains press
        // into the deformed faces, not into the undeformed ones. The saved
        // overlaps are the run's own (restore_state below puts the walls
        // exactly where they were), so the initial-overlap check of a new
        // specimen does not apply.
        boundary->restore(saved);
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

    state.system.restore_state(c.state);
    double velocity_damping = 0;
    io::load_field(run, "velocity_damping", velocity_damping, where + ": run");
    state.system.set_velocity_damping(velocity_damping);
    if (!boundary_restored)
      state.boundary->restore(
        c.layers.group("boundary", where + ": checkpoint"));
    io::load_fields(run, state, where + ": run");

    io::prepare_output_directory(p.output_directory);
    std::cout << "restart: t = " << short_number(state.system.time(), 6)
              << " s, phase " << phase_name(cursor.phase)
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
