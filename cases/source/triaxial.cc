#include <cases/build_info.h>
#include <cases/elastic_boundary.h>
#include <cases/particle_file.h>
#include <cases/plausibility.h>
#include <cases/run_support.h>
#include <cases/triaxial.h>
#include <dem/exceptions.h>
#include <dem/portable_math.h>
#include <dem/specimen.h>

#include "triaxial_outputs.h"
#include <io/atomic_file.h>
#include <io/checkpoint.h>
#include <io/fields.h>
#include <io/history_table.h>
#include <io/json_writer.h>
#include <io/snapshot_series.h>
#include <mpi.h>
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <iomanip>
#include <iostream>
#include <limits>
#include <mutex>
#include <sstream>
#include <thread>

namespace cases
{
  namespace
  {
    /// Grain energy: kinetic + elastic + potential.
    double
    grain_energy(const dem::System &system)
    {
      return system.energies().total();
    }
  } // namespace



  SpecimenState::SpecimenState(dem::System                       s,
                               std::unique_ptr<SpecimenBoundary> b)
    : system(std::move(s))
    , boundary(std::move(b))
  {}


  SpecimenState::SpecimenState(const SpecimenState &other)
    : cursor(other.cursor)
    , after_step(other.after_step)
    , system(other.system)
    , boundary(other.boundary->clone())
    , history(other.history)
    , reference_width(other.reference_width)
    , reference_height(other.reference_height)
    , reference_top(other.reference_top)
    , input_work(other.input_work)
    , initial_energy(other.initial_energy)
    , consolidation_time(other.consolidation_time)
    , consolidated_widths(other.consolidated_widths)
    , peak_widths(other.peak_widths)
  {}


  SpecimenState &
  SpecimenState::operator=(const SpecimenState &other)
  {
    if (this != &other)
      {
        cursor              = other.cursor;
        after_step          = other.after_step;
        system              = other.system;
        boundary            = other.boundary->clone();
        history             = other.history;
        reference_width     = other.reference_width;
        reference_height    = other.reference_height;
        reference_top       = other.reference_top;
        input_work          = other.input_work;
        initial_energy      = other.initial_energy;
        consolidation_time  = other.consolidation_time;
        consolidated_widths = other.consolidated_widths;
        peak_widths         = other.peak_widths;
      }
    return *this;
  }


  std::vector<double>
  grain_width_profile(const dem::ParticleStore &g,
                      const double              bottom,
                      const double              top)
  {
    // §2.6 item 8: per bin of height, the grains' extent across.
    const unsigned int  n = lateral_profile_bins;
    std::vector<double> low(n, std::numeric_limits<double>::infinity());
    std::vector<double> high(n, -std::numeric_limits<double>::infinity());
    const double        height = top - bottom;
    for (std::size_t i = 0; i < g.size(); ++i)
      {
        const double z = (g.y[i] - bottom) / height;
        const int    k = std::clamp(static_cast<int>(std::floor(z * n)),
                                 0,
                                 static_cast<int>(n) - 1);
        double       e = g.radius[i];
        if (g.shape[i] == dem::Shape::ellipse)
          {
            const double a = g.semi_major[i], b = g.semi_minor[i];
            const double c = g.axis_x[i], s = g.axis_y[i];
            e = std::sqrt(a * a * c * c + b * b * s * s);
          }
        low[k]  = std::min(low[k], g.x[i] - e);
        high[k] = std::max(high[k], g.x[i] + e);
      }
    std::vector<double> widths(n, 0.0);
    for (unsigned int k = 0; k < n; ++k)
      if (high[k] > low[k])
        widths[k] = high[k] - low[k];
    return widths;
  }


  void
  write_lateral_profile_csv(const std::string         &path,
                            const std::vector<double> &consolidated,
                            const std::vector<double> &peak)
  {
    io::AtomicFile file(path);
    std::ostream  &out = file.stream();
    out << std::setprecision(17)
        << "z_over_height,width_consolidated,width_peak,lateral_strain_peak\n";
    const std::size_t n = consolidated.size();
    for (std::size_t k = 0; k < n; ++k)
      {
        const double strain = consolidated[k] > 0 ?
                                -(peak[k] - consolidated[k]) / consolidated[k] :
                                std::numeric_limits<double>::quiet_NaN();
        out << (k + 0.5) / n << ',' << consolidated[k] << ',' << peak[k] << ','
            << strain << '\n';
      }
    file.commit();
  }


  SpecimenState
  build_specimen(const TriaxialParameters &p)
  {
    const SpecimenParameters &sp = p.specimen;
    const double              r  = sp.particle_radius;
    const double              L  = 2 * r * sp.width;
    const double              h  = 2 * r * sp.height;
    dem::ParticleStore        particles;
    double                    top = h;
    if (sp.arrangement == "lattice")
      {
        // §2.1: the Fig. 1 arrangement fills [0, L] × [0, h] exactly.
        dem::RegularArrangementParameters lattice;
        lattice.radius                    = r;
        lattice.columns                   = static_cast<unsigned>(sp.width);
        lattice.rows                      = static_cast<unsigned>(sp.height);
        lattice.ellipse_fraction          = sp.ellipse_fraction;
        lattice.ellipses_in_boundary_rows = sp.ellipses_in_boundary_rows;
        lattice.seed                      = sp.seed;
        lattice.disk_material             = sp.disk_material;
        lattice.ellipse_material          = sp.ellipse_material;
        lattice.disk_density    = p.materials[sp.disk_material].density;
        lattice.ellipse_density = p.materials[sp.ellipse_material].density;
        particles               = dem::make_regular_arrangement(lattice);
      }
    else
      {
        dem::RandomPackingParameters random;
        random.width            = L;
        random.height           = h;
        random.max_radius       = r;
        random.min_radius       = r * sp.min_radius_ratio;
        random.ellipse_fraction = sp.ellipse_fraction;
        random.aspect_ratio     = sp.aspect_ratio;
        random.seed             = sp.seed;
        random.disk_material    = sp.disk_material;
        random.ellipse_material = sp.ellipse_material;
        random.disk_density     = p.materials[sp.disk_material].density;
        random.ellipse_density  = p.materials[sp.ellipse_material].density;
        particles               = dem::make_random_packing(random);
        top                     = h + r;
      }

    // Every specimen settles and consolidates in the rigid box; the elastic
    // frame takes over the consolidated specimen
    // (take_over_consolidated_specimen). The walls reach
    // 4 r beyond the corners (they move by far less).
    dem::System          system(std::move(particles),
                       p.materials,
                       RigidBoundary::box_walls(L,
                                                top,
                                                4 * r,
                                                p.boundary.wall_material,
                                                p.boundary.platen_friction,
                                                p.boundary.side_friction),
                       p.system);
    dem::ServoParameters servo = p.boundary.servo;
    if (servo.max_velocity == 0) // auto: 1e-3 r per step
      servo.max_velocity = 1e-3 * r / system.time_step();
    // Every rank of a sweep builds the same specimen: one report.
    int mpi_on = 0, rank = 0;
    MPI_Initialized(&mpi_on);
    if (mpi_on)
      MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    if (rank == 0)
      report_warnings(specimen_warnings(p, system.time_step()));
    auto                      boundary = std::make_unique<RigidBoundary>(servo);
    SpecimenState             state(std::move(system), std::move(boundary));
    const BoundaryMeasurement m = state.boundary->measure(state.system);
    state.reference_width       = m.width();
    state.reference_height      = m.height();
    state.reference_top         = m.top;
    state.initial_energy        = grain_energy(state.system);
    return state;
  }


  void
  take_over_consolidated_specimen(SpecimenState            &state,
                                  const TriaxialParameters &p)
  {
    if (p.boundary.boundary == "rigid")
      return;
    // The frame fits the consolidated specimen: its inner faces lie where
    // the rigid walls are (the grains touch them with the overlaps of p).
    const BoundaryMeasurement m = state.boundary->measure(state.system);
    const dem::ParticleStore &s = state.system.particles();
    auto boundary = std::make_unique<ElasticBoundary>(p, m.width(), m.height());
    dem::ParticleStore particles = s;
    for (std::size_t i = 0; i < particles.size(); ++i)
      {
        particles.x[i] -= m.left;
        particles.y[i] -= m.bottom;
      }
    const double time = state.system.time();
    dem::System  system(std::move(particles),
                       p.materials,
                       boundary->walls(),
                       p.system);
    system.set_time(time);
    // The grain contacts keep their tangential springs (§2.7).
    system.set_pair_history(state.system.pair_history());
    // The grains keep consolidating with the damping they had (a restart
    // in this stage sets it anew, and must give the same run).
    system.set_velocity_damping(state.system.get_velocity_damping());
    state.system   = std::move(system);
    state.boundary = std::move(boundary);
  }


  void
  advance(SpecimenState &state, const LoadTargets &targets)
  {
    state.boundary->before_step(state.system, targets);
    try
      {
        state.system.step();
      }
    catch (const dem::Error &e)
      {
        const std::string advice = state.boundary->instability_advice();
        if (advice.empty())
          throw;
        throw dem::Error(e.what() + advice);
      }
    state.boundary->after_step(state.system);
    state.input_work += state.boundary->step_work(state.system);
  }


  HistoryRow
  measure(const SpecimenState &state, const Phase phase)
  {
    const dem::System        &system = state.system;
    const BoundaryMeasurement m      = state.boundary->measure(system);
    const dem::Energies       e      = system.energies();
    HistoryRow                r;
    r.time                = system.time();
    r.phase               = phase;
    r.width               = m.width();
    r.height              = m.height();
    r.top_displacement    = state.reference_top - m.top;
    r.axial_strain        = r.top_displacement / state.reference_height;
    r.axial_stress        = m.load_cell_force / r.width;
    r.top_axial_stress    = m.top_force / r.width;
    r.bottom_grain_stress = m.bottom_force / r.width;
    // §2.6 item 4: the weight of the grains along the axis (gravity points
    // down: −g_y > 0).
    double weight = 0;
    for (const double mass : system.particles().mass)
      weight += mass;
    weight *= -system.parameters().gravity.y;
    r.weight_corrected_bottom_stress = (m.bottom_force - weight) / r.width;
    r.lateral_strain =
      -(r.width - state.reference_width) / state.reference_width;
    r.volumetric_strain =
      1.0 -
      r.width * r.height / (state.reference_width * state.reference_height);
    r.confining_stress = 0.5 * (m.left_force + m.right_force) / r.height;
    r.deviator_stress  = r.axial_stress - r.confining_stress;
    r.shear_strain     = r.axial_strain - r.lateral_strain;
    r.shear_stress     = 0.5 * r.deviator_stress;
    const std::array<double, 4> love = system.contact_stress_sum();
    const double                area = r.width * r.height;
    r.love_mean_stress               = 0.5 * (love[0] + love[3]) / area;
    r.love_deviator_stress           = (love[3] - love[0]) / area;
    r.kinetic_energy                 = e.kinetic();
    r.elastic_energy                 = e.elastic;
    r.boundary_energy                = state.boundary->stored_energy();
    // The work exchanged with the grains less their energy change (§2.6
    // item 4): the frame's stored energy, the cell pressure's pre-stress
    // included, never passed through the grains.
    r.dissipated_work = state.input_work - (e.total() - state.initial_energy);
    r.unbalanced_force_ratio = system.unbalanced_force_ratio();
    return r;
  }


  namespace
  {
    /// One protocol step: the boundary's motion, the DEM step, the row of
    /// history when it is due, then the run's hook (checkpoints, signals).
    void
    protocol_step(SpecimenState            &state,
                  const LoadTargets        &targets,
                  const TriaxialParameters &p)
    {
      advance(state, targets);
      dem::System &system = state.system;
      if (system.time() >= state.cursor.next_sample - 0.5 * system.time_step())
        {
          state.history.push_back(measure(state, state.cursor.phase));
          state.cursor.next_sample += p.period() / p.cyclic.samples_per_cycle;
        }
      if (state.after_step)
        state.after_step(state);
    }

    /// The pressure of the consolidation at time t: a ramp from 0 to p.
    double
    ramped_pressure(const ConsolidationParameters &c,
                    const double                   start,
                    const double                   t)
    {
      return c.confining_pressure *
             (c.pressure_ramp > 0 ?
                std::min(1.0, (t - start) / c.pressure_ramp) :
                1.0);
    }

    /**
     * What a consolidation that did not converge saw, and what to change:
     * no contacts between the grains (the specimen never formed), faces
     * that touch no grain, a servo at its velocity clamp. "" if none of
     * these.
     */
    std::string
    consolidation_diagnosis(const SpecimenState       &state,
                            const TriaxialParameters  &p,
                            const BoundaryMeasurement &m,
                            const bool                 rigid_stage)
    {
      const dem::System       &system = state.system;
      std::vector<std::string> seen;
      if (system.n_contacts() == 0)
        seen.push_back(
          "no two of the " + std::to_string(system.particles().size()) +
          " grains touch: the specimen never formed (check specimen/width, "
          "height and particle radius, consolidation/settling time and "
          "time/gravity)");
      std::string loose;
      for (const auto &[face, force] :
           {std::pair<const char *, double>{"bottom", m.bottom_force},
            {"top", m.top_force},
            {"left", m.left_force},
            {"right", m.right_force}})
        if (!(force > 0))
          loose += (loose.empty() ? "" : ", ") + std::string(face);
      if (!loose.empty())
        seen.push_back("the " + loose +
                       " face(s) touch no grain (no force): the walls do "
                       "not reach the specimen");
      if (rigid_stage && p.boundary.boundary == "rigid")
        {
          const double clamp = p.boundary.servo.max_velocity > 0 ?
                                 p.boundary.servo.max_velocity :
                                 1e-3 * p.radius() / system.time_step();
          std::string  saturated;
          for (const auto &[face, k] :
               {std::pair<const char *, unsigned>{"top", rigid_walls::top},
                {"left", rigid_walls::left},
                {"right", rigid_walls::right}})
            {
              const dem::Wall &w = system.walls()[k];
              if (!w.velocities.empty() &&
                  dem::norm(w.velocities[0]) >= (1 - 1e-9) * clamp)
                saturated +=
                  (saturated.empty() ? "" : ", ") + std::string(face);
            }
          if (!saturated.empty())
            seen.push_back("the servo of the " + saturated +
                           " wall(s) runs at its velocity clamp " +
                           short_number(clamp) +
                           " m/s (raise boundary/servo max velocity, or "
                           "consolidation/time limit)");
        }
      std::string text;
      for (const std::string &s : seen)
        text += (text.empty() ? "" : "; ") + s;
      return text;
    }

    /**
     * Steps the consolidation until the criteria of ConsolidationParameters
     * hold, from cursor.phase_start: with the pressure ramp (the rigid
     * stage) or at p from the start (the elastic frame fitted to the
     * consolidated specimen). A dem::Error after the time limit.
     */
    void
    consolidate_to_equilibrium(SpecimenState            &state,
                               const TriaxialParameters &p,
                               const bool                ramp)
    {
      const ConsolidationParameters &c              = p.consolidation;
      dem::System                   &system         = state.system;
      const std::uint64_t            check_interval = 50;
      LoadTargets                    targets;
      targets.phase          = Phase::consolidate;
      const double start     = state.cursor.phase_start;
      const double p_ref     = std::max(c.confining_pressure, 1e-300);
      const double ramp_time = ramp ? c.pressure_ramp : 0.0;
      Progress     progress(ramp ? "consolidate" : "consolidate (frame)",
                        start,
                        start + c.time_limit);
      while (true)
        {
          targets.pressure = ramp ? ramped_pressure(c, start, system.time()) :
                                    c.confining_pressure;
          protocol_step(state, targets, p);
          progress.update(system.time());
          if (system.step_count() % check_interval != 0)
            continue;
          const BoundaryMeasurement m = state.boundary->measure(system);
          const double              top_error =
            std::abs(m.top_force / m.width() - c.confining_pressure) / p_ref;
          const double left_error =
            std::abs(m.left_force / m.height() - c.confining_pressure) / p_ref;
          const double right_error =
            std::abs(m.right_force / m.height() - c.confining_pressure) / p_ref;
          const double        ufr = system.unbalanced_force_ratio();
          const dem::Energies e   = system.energies();
          const double ke = e.elastic > 0 ? e.kinetic() / e.elastic : 1.0;
          // The rigid walls are servo-controlled to p; the elastic frame
          // carries p as a load on its outer faces, and the grains feel it
          // less what the membranes and platens carry themselves: there
          // only the force balance and the kinetic energy decide.
          const double stress_error =
            c.confining_pressure > 0 && ramp ?
              std::max({top_error, left_error, right_error}) :
              0.0;
          if (system.time() - start >= ramp_time &&
              stress_error < c.stress_tolerance &&
              ufr < c.unbalanced_force_ratio && ke < c.kinetic_energy_ratio)
            break;
          if (system.time() - start > c.time_limit)
            {
              const std::string seen =
                consolidation_diagnosis(state, p, m, ramp);
              throw dem::Error(
                std::string("consolidation") +
                (ramp ? "" : " against the elastic frame") +
                " did not converge within the time limit of " +
                short_number(c.time_limit) + " s: wall stress error " +
                short_number(stress_error) + " (tolerance " +
                short_number(c.stress_tolerance) +
                "), unbalanced force ratio " + short_number(ufr) +
                " (threshold " + short_number(c.unbalanced_force_ratio) +
                "), kinetic/elastic energy " + short_number(ke) +
                " (threshold " + short_number(c.kinetic_energy_ratio) + ")." +
                (seen.empty() ? std::string() : " Seen: " + seen + ".") +
                " Raise 'consolidation/time limit', relax the thresholds, "
                "or check the servo settings and the particle damping.");
            }
        }
      progress.finish();
    }

    /// s(t) of the cyclic phase (§2.6 item 3).
    std::function<double(double)>
    lowering(const TriaxialParameters &p,
             const double              amplitude,
             const double              t0)
    {
      const double omega = p.angular_frequency(), phi0 = p.cyclic.phase;
      return [amplitude, omega, t0, phi0](const double t) {
        return amplitude * (1.0 + dem::portable::sin(omega * (t - t0) + phi0));
      };
    }
  } // namespace


  void
  settle_and_consolidate(SpecimenState            &state,
                         const TriaxialParameters &p,
                         const std::string        &directory)
  {
    const ConsolidationParameters &c              = p.consolidation;
    dem::System                   &system         = state.system;
    RunCursor                     &cursor         = state.cursor;
    const std::uint64_t            check_interval = 50;

    // 1. Settling under gravity with the walls fixed (§2.6 item 1).
    if (cursor.phase == Phase::settle)
      {
        system.set_velocity_damping(c.damping);
        LoadTargets targets;
        targets.phase    = Phase::settle;
        const double end = cursor.phase_start + c.settling_time;
        Progress     progress("settle", cursor.phase_start, end);
        while (system.time() < end - 0.5 * system.time_step())
          {
            protocol_step(state, targets, p);
            progress.update(system.time());
            if (system.step_count() % check_interval == 0 &&
                system.unbalanced_force_ratio() < c.unbalanced_force_ratio)
              break;
          }
        cursor.phase       = Phase::consolidate;
        cursor.phase_start = system.time();
      }

    // 2. Consolidation (§2.6 item 2): the rigid top descends onto the
    //    settled grains, p rises over the ramp and the servo-controlled
    //    walls hold it on every face until equilibrium. With the elastic
    //    boundary the FE frame then replaces the rigid box around the
    //    consolidated specimen (take_over_consolidated_specimen) and the
    //    specimen comes to equilibrium again against the membranes under
    //    the cell pressure. Fitting the frame to a consolidated specimen
    //    keeps every side grain in contact with the membrane: around a
    //    loose settled packing the unsupported membrane would fold in
    //    between the grains under p.
    if (cursor.phase == Phase::consolidate && !cursor.done)
      {
        if (!cursor.taken_over)
          {
            state.boundary->prepare_consolidation(system);
            cursor.taken_over = true;
          }
        system.set_velocity_damping(c.damping);
        const bool elastic = p.boundary.boundary == "elastic";
        if (!cursor.frame_fitted)
          {
            consolidate_to_equilibrium(state, p, true);
            if (elastic)
              {
                take_over_consolidated_specimen(state, p);
                cursor.frame_fitted = true;
                cursor.phase_start  = system.time();
                say("run: the elastic frame takes over at t = " +
                    short_number(system.time()) + " s");
              }
          }
        if (cursor.frame_fitted)
          consolidate_to_equilibrium(state, p, false);
        system.set_velocity_damping(0);
        state.history.push_back(measure(state, Phase::consolidate));

        // The strains of the cyclic phase are measured from here.
        const BoundaryMeasurement m = state.boundary->measure(system);
        state.reference_width       = m.width();
        state.reference_height      = m.height();
        state.reference_top         = m.top;
        state.consolidation_time    = system.time();
        state.consolidated_widths =
          grain_width_profile(system.particles(), m.bottom, m.top);
        cursor.done = true;
        if (p.snapshots && !directory.empty())
          {
            picture(system,
                    *state.boundary,
                    directory,
                    "specimen_consolidated",
                    "after consolidation, p = " +
                      short_number(c.confining_pressure) + " Pa");
            state.boundary->write_fields(directory + "/frame_consolidated",
                                         0,
                                         system.time());
          }
      }
  }


  CyclicResult
  run_cyclic(SpecimenState             state,
             const double              amplitude,
             const TriaxialParameters &p,
             const std::string        &directory)
  {
    // The picture at peak load and the loops are drawn after the cyclic
    // phase (with the sweep's other plots, in a sweep), so that its
    // wall_seconds time the run, not matplotlib.
    PlotBatch      pictures;
    const auto     wall_start = std::chrono::steady_clock::now();
    dem::System   &system     = state.system;
    RunCursor     &cursor     = state.cursor;
    const double   omega      = p.angular_frequency();
    const double   period     = p.period();
    const double   t0         = state.consolidation_time;
    const unsigned n          = p.cyclic.cycles;
    const double   t_end      = t0 + n * period;
    if (!cursor.cycling)
      {
        report_warnings(amplitude_warnings(p, amplitude));
        cursor.phase       = Phase::cyclic;
        cursor.cycling     = true;
        cursor.done        = false;
        cursor.phase_start = t0;
        cursor.amplitude   = amplitude;
        cursor.next_sample = t0 + period / p.cyclic.samples_per_cycle;
      }
    // The last cycle's peak of s(t): ω τ + φ0 = π/2 (mod 2π).
    double peak = std::fmod(M_PI / 2 - p.cyclic.phase, 2 * M_PI);
    if (peak < 0)
      peak += 2 * M_PI;
    const double t_peak = t0 + (n - 1) * period + peak / omega;

    LoadTargets targets;
    targets.phase    = Phase::cyclic;
    targets.pressure = p.consolidation.confining_pressure;
    targets.lowering = lowering(p, cursor.amplitude, t0);
    // The rows to come, allocated once (no allocation in the step loop).
    state.history.reserve(
      state.history.size() +
      static_cast<std::size_t>(n) * p.cyclic.samples_per_cycle + 16);
    // Snapshots for ParaView: particles.xdmf (HDF5) and the FE fields.
    const double snapshot_interval =
      p.snapshots_per_cycle > 0 ? period / p.snapshots_per_cycle : 0.0;
    io::SnapshotSeries snapshots(directory, "particles");
    if (cursor.snapshots > 0)
      snapshots.resume(system.time());
    auto snapshot_due = [&]() {
      return snapshot_interval > 0 &&
             system.time() >= t0 + cursor.snapshots * snapshot_interval -
                                0.5 * system.time_step() &&
             system.time() < t_end + 0.5 * system.time_step();
    };
    if (snapshot_due())
      {
        snapshots.write(system);
        state.boundary->write_fields(directory + "/frame",
                                     static_cast<unsigned>(cursor.snapshots),
                                     system.time());
        ++cursor.snapshots;
      }
    Progress progress("cyclic s0 = " + short_number(amplitude), t0, t_end);
    while (system.time() < t_end - 0.5 * system.time_step())
      {
        protocol_step(state, targets, p);
        if (snapshot_due())
          {
            snapshots.write(system);
            state.boundary->write_fields(directory + "/frame",
                                         static_cast<unsigned>(
                                           cursor.snapshots),
                                         system.time());
            ++cursor.snapshots;
          }
        if (!cursor.peak_taken &&
            system.time() >= t_peak - 0.5 * system.time_step())
          {
            cursor.peak_taken           = true;
            const BoundaryMeasurement m = state.boundary->measure(system);
            state.peak_widths =
              grain_width_profile(system.particles(), m.bottom, m.top);
            if (p.snapshots)
              {
                picture(system,
                        *state.boundary,
                        directory,
                        "specimen_peak",
                        "peak load, s0 = " + short_number(amplitude) + " m");
                state.boundary->write_fields(directory + "/frame_peak",
                                             0,
                                             system.time());
              }
          }
        progress.update(system.time());
      }
    progress.finish();
    cursor.done = true;

    // Loops of the cyclic phase (§2.6 items 5–6), from the consolidated
    // state at t0 on.
    // The deviator of the load cell, or of the grains on the bottom platen
    // (cyclic loading/axial stress).
    // (or the weight-corrected bottom stress).
    const std::string &choice_name = p.cyclic.axial_stress;
    const auto         deviator    = [&choice_name](const HistoryRow &r) {
      if (choice_name == "grains")
        return r.bottom_grain_stress - r.confining_stress;
      if (choice_name == "weight_corrected")
        return r.weight_corrected_bottom_stress - r.confining_stress;
      return r.deviator_stress;
    };
    CyclicSeries      series;
    const HistoryRow *start = nullptr;
    for (const HistoryRow &r : state.history)
      if (r.phase == Phase::consolidate)
        start = &r;
    series.time.push_back(t0);
    series.axial_strain.push_back(0);
    series.deviator_stress.push_back(start ? deviator(*start) : 0);
    series.lateral_strain.push_back(0);
    series.volumetric_strain.push_back(0);
    series.grain_deviator_stress.push_back(
      start ? start->bottom_grain_stress - start->confining_stress : 0);
    for (const HistoryRow &r : state.history)
      if (r.phase == Phase::cyclic)
        {
          series.time.push_back(r.time);
          series.axial_strain.push_back(r.axial_strain);
          series.deviator_stress.push_back(deviator(r));
          series.lateral_strain.push_back(r.lateral_strain);
          series.volumetric_strain.push_back(r.volumetric_strain);
          series.grain_deviator_stress.push_back(r.bottom_grain_stress -
                                                 r.confining_stress);
        }
    LoopParameters loop_parameters;
    loop_parameters.period        = period;
    loop_parameters.start_time    = t0;
    loop_parameters.poisson_ratio = p.analysis_poisson_ratio;
    CyclicResult result;
    result.amplitude = amplitude;
    result.loops     = compute_loops(series, loop_parameters);
    const RepresentativeLoop choice =
      p.cyclic.representative_loop == "last_cycle" ?
        RepresentativeLoop::last_cycle :
        RepresentativeLoop::mean_of_last_half;
    result.backbone     = backbone_point(amplitude, result.loops, choice);
    result.wall_seconds = std::chrono::duration<double>(
                            std::chrono::steady_clock::now() - wall_start)
                            .count();

    write_history(directory + "/history.csv", state.history);
    write_loops_csv(directory + "/loops.csv", result.loops);
    write_lateral_profile_csv(directory + "/lateral_profile.csv",
                              state.consolidated_widths,
                              state.peak_widths);
    write_parameters(directory, p);
    {
      std::vector<std::string> warnings =
        specimen_warnings(p, system.time_step());
      for (const std::string &w : amplitude_warnings(p, amplitude))
        warnings.push_back(w);
      const BackbonePoint &b = result.backbone;
      // §2.6.1: how quasi-static the loading was.
      const InertialNumber inertial =
        inertial_number(system.particles(),
                        p.materials,
                        b.strain_amplitude,
                        p.cyclic.frequency,
                        p.consolidation.confining_pressure);
      const std::vector<std::string> inertia_warnings =
        inertial_number_warnings(inertial);
      report_warnings(inertia_warnings);
      for (const std::string &w : inertia_warnings)
        warnings.push_back(w);
      io::AtomicFile file(directory + "/run.json");
      io::JsonWriter json(file.stream());
      json.number("amplitude", amplitude)
        .text("boundary", state.boundary->name())
        .text("axial_stress", p.cyclic.axial_stress)
        .text("axial_stress_column", axial_stress_column(p.cyclic.axial_stress))
        .number("strain_amplitude", b.strain_amplitude)
        .number("stress_amplitude", b.stress_amplitude)
        .number("secant_modulus", b.secant_modulus)
        .number("damping_ratio", b.damping_ratio)
        .number("consolidated_width", state.reference_width)
        .number("consolidated_height", state.reference_height)
        .integer("particles", system.particles().size())
        .number("time_step", system.time_step())
        .text("time_step_limit", system.time_step_limits().binding())
        .texts("warnings", warnings)
        .number("wall_seconds", result.wall_seconds);
      // Which loops stand for the run, and how steady they are (§2.6
      // item 7).
      std::vector<double> used;
      for (const unsigned int k : representative_cycles(result.loops, choice))
        used.push_back(k);
      json.numbers("loops_used", used)
        .number("stress_amplitude_drift_per_cycle",
                stress_amplitude_drift_per_cycle(result.loops, choice))
        .number("inertial_number", inertial.value)
        .number("peak_strain_rate", inertial.strain_rate)
        .number("mean_grain_diameter", inertial.diameter)
        .number("grain_density", inertial.density)
        .number("confining_pressure", inertial.pressure)
        .number("frequency", p.cyclic.frequency);
      json.inline_object("boundary_seconds");
      for (const auto &[part, seconds] : state.boundary->timings())
        json.number(part, seconds);
      json.end_object();
      write_build_info(json, build_info());
      json.end();
      file.commit();
    }
    run_plot("plot_loops.py",
             {directory, "--output", directory + "/loops.png"});
    return result;
  }


} // namespace cases
