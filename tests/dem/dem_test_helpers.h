#ifndef tests_dem_dem_test_helpers_h
#define tests_dem_dem_test_helpers_h

// Small builders shared by the DEM tests.

#include <dem/material.h>
#include <dem/specimen.h>
#include <dem/system.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace dem_test
{
  /// Glass of doc/verification.md §1: E = 48 GPa,
  /// ν = 0.2, ρ = 2800 kg/m³.
  inline dem::Material
  glass(const double restitution = 1.0, const double friction = 0.0)
  {
    dem::Material m;
    m.density       = 2800;
    m.young_modulus = 48e9;
    m.poisson_ratio = 0.2;
    m.restitution   = restitution;
    m.friction      = friction;
    return m;
  }

  /// The paper's lattice of disks of radius 1 mm, `rows` × `columns` sites,
  /// with half the site pairs ellipses (also in the boundary rows), the
  /// lowest row's ellipses resting on y = 0; with two materials the particles
  /// alternate between materials 0 and 1. `width` and `height`: the lattice's
  /// extent.
  struct HalfEllipseLattice
  {
    dem::ParticleStore particles;
    double             width, height;
  };

  inline HalfEllipseLattice
  half_ellipse_lattice(const unsigned rows,
                       const unsigned columns,
                       const bool     two_materials)
  {
    dem::RegularArrangementParameters lattice;
    lattice.radius                    = 0.001;
    lattice.rows                      = rows;
    lattice.columns                   = columns;
    lattice.ellipse_fraction          = 0.5;
    lattice.ellipses_in_boundary_rows = true;
    lattice.origin       = {0, dem::paper_ellipse_minor_axis(0.001) - 0.001};
    dem::ParticleStore s = dem::make_regular_arrangement(lattice);
    if (two_materials)
      for (std::size_t i = 0; i < s.size(); ++i)
        s.material[i] = i % 2;
    return {s,
            2 * lattice.radius * lattice.columns,
            2 * lattice.radius * lattice.rows};
  }

  /// Parameters without gravity and with the given contact law.
  inline dem::SystemParameters
  parameters(const std::string &normal_law, const double time_step = 0)
  {
    dem::SystemParameters p;
    p.gravity            = {0, 0};
    p.time_step          = time_step;
    p.contact.normal_law = normal_law;
    return p;
  }

  /// The four walls of the box [x0, x1] × [y0, y1] (normal-only unless
  /// told otherwise).
  inline std::vector<dem::Wall>
  box(const double x0,
      const double y0,
      const double x1,
      const double y1,
      const bool   tangential = false)
  {
    return {
      dem::make_straight_wall("bottom", {x0, y0}, {x1, y0}, 0, tangential),
      dem::make_straight_wall("top", {x0, y1}, {x1, y1}, 0, tangential),
      dem::make_straight_wall("left", {x0, y0}, {x0, y1}, 0, tangential),
      dem::make_straight_wall("right", {x1, y0}, {x1, y1}, 0, tangential)};
  }

  /**
   * half_ellipse_lattice(rows, columns, two_materials) in a box twice its
   * height under gravity, in its initial state (it falls): soft glass (E =
   * 10 MPa, e = 0.5, μ = 0.3) with the `paper` law; with two materials the
   * second has E = 20 MPa and μ = 0.5.
   */
  inline dem::System
  falling_half_ellipse_lattice(const unsigned rows,
                               const unsigned columns,
                               const bool     two_materials)
  {
    const HalfEllipseLattice lattice =
      half_ellipse_lattice(rows, columns, two_materials);
    std::vector<dem::Material> materials{glass(0.5, 0.3)};
    materials[0].young_modulus = 1e7;
    if (two_materials)
      {
        materials.push_back(materials[0]);
        materials[1].young_modulus = 2e7;
        materials[1].friction      = 0.5;
      }
    dem::SystemParameters p = parameters("paper");
    p.gravity               = {0, -9.81};
    return dem::System(lattice.particles,
                       materials,
                       box(0, 0, lattice.width, 2 * lattice.height, false),
                       p);
  }

  /**
   * The energy errors of an elastic frictionless run (e = 1, μ = 0), step
   * by step: the largest |E − E₀| / E₀ and the sum over collision events of
   * |ΔE| / E₀. A collision event is a stretch of steps with a contact in
   * touch; between events E is the kinetic energy exactly, so each event's
   * energy change is measured exactly.
   */
  struct CollisionEnergyErrors
  {
    explicit CollisionEnergyErrors(const double initial_energy)
      : e0(initial_energy)
      , e_before(initial_energy)
    {}

    /// After a step, its total energy and whether a contact touches;
    /// returns true when the step ended an event.
    bool
    add_step(const double energy, const bool touching)
    {
      max_error = std::max(max_error, std::abs(energy - e0) / e0);
      if (touching)
        {
          in_event = true;
          return false;
        }
      const bool ended = in_event;
      if (ended)
        {
          event_error += std::abs(energy - e_before) / e0;
          ++events;
        }
      in_event = false;
      e_before = energy;
      return ended;
    }

    double      e0, e_before;
    bool        in_event    = false;
    double      max_error   = 0;
    double      event_error = 0;
    std::size_t events      = 0;
  };
} // namespace dem_test

#endif
