// The elastic frame's interface (doc/design.md §2.7–2.8): mesh and ids, inner
// face polylines, boundary-condition switching without refactorisation
// per step, reactions and their sign, energy balance, checkpoints, output,
// and what the platens' thickness changes on the inner faces.

#include <deal.II/base/mpi.h>
#include <deal.II/grid/tria.h>

#include <fem/elastic_frame.h>
#include <fem/frame_mesh.h>

#include <gtest/gtest.h>

#include "frame_test_support.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>

using namespace dealii;

namespace
{
  using frame_test::add_loads;
  using frame_test::max_difference;
  using frame_test::Vec;

  // Coarser than the default (2 mm elements) to keep the suite fast.
  fem::FrameParameters
  coarse_frame()
  {
    fem::FrameParameters prm;
    prm.max_inner_element_length = 0.002;
    return prm;
  }

  constexpr double L = 0.04, h = 0.08, t_p = 0.01, t_m = 0.001;
} // namespace

// Ids and geometry of the default mesh: the inner faces use 1 mm elements,
// every boundary id has the expected total length, and cells carry the
// platen or membrane id by position. Lengths are sums of exact edge
// lengths: 1e-12 relative.
TEST(Frame, MeshIdsAndElementLength)
{
  Triangulation<2>     tria;
  fem::FrameParameters prm;
  const double         element = fem::make_frame_mesh(tria, prm);
  EXPECT_NEAR(element, 0.001, 1e-15);
  EXPECT_EQ(tria.n_active_cells(), 2u * 42u * 10u + 2u * 80u);

  std::map<types::boundary_id, double> length;
  for (const auto &cell : tria.active_cell_iterators())
    {
      const Point<2> c         = cell->center();
      const bool     in_platen = c[1] < 0. || c[1] > h;
      EXPECT_EQ(cell->material_id(),
                in_platen ? fem::frame_ids::platen : fem::frame_ids::membrane);
      EXPECT_FALSE(c[0] > 0. && c[0] < L && c[1] > 0. && c[1] < h); // hole
      for (const auto &face : cell->face_iterators())
        if (face->at_boundary())
          length[face->boundary_id()] += face->measure();
    }
  namespace id                                        = fem::frame_ids;
  const std::map<types::boundary_id, double> expected = {{id::bottom_inner, L},
                                                         {id::top_inner, L},
                                                         {id::left_inner, h},
                                                         {id::right_inner, h},
                                                         {id::bottom,
                                                          L + 2 * t_m},
                                                         {id::top, L + 2 * t_m},
                                                         {id::left_outer, h},
                                                         {id::right_outer, h},
                                                         {id::other, 4 * t_p}};
  ASSERT_EQ(length.size(), expected.size());
  for (const auto &[b, l] : expected)
    EXPECT_NEAR(length[b], l, 1e-12 * l) << "boundary id " << b;

  // A coarser bound: ⌈L / 0.003⌉ = 14 elements of 2.857 mm, ⌈h / 0.003⌉ = 27.
  prm.max_inner_element_length = 0.003;
  Triangulation<2> coarse;
  EXPECT_NEAR(fem::make_frame_mesh(coarse, prm), h / 27., 1e-15);
}

// Polylines: support points in order along each face, from corner to corner,
// one per element end plus p − 1 inside; for Q3 the interior points are the
// Gauss–Lobatto points ξ = (1 ∓ 1/√5)/2 and face_coordinate() maps onto
// them. Exact arithmetic on mesh coordinates: 1e-14.
TEST(Frame, InnerFacePolylines)
{
  for (const unsigned int degree : {2u, 3u})
    {
      fem::FrameParameters prm = coarse_frame();
      prm.degree               = degree;
      fem::ElasticFrame frame(prm, MPI_COMM_SELF);
      EXPECT_NEAR(frame.inner_element_length(), 0.002, 1e-15);

      const std::map<fem::FrameFace, std::pair<Vec, Vec>> corners = {
        {fem::FrameFace::bottom, {{{0., 0.}}, {{L, 0.}}}},
        {fem::FrameFace::top, {{{0., h}}, {{L, h}}}},
        {fem::FrameFace::left, {{{0., 0.}}, {{0., h}}}},
        {fem::FrameFace::right, {{{L, 0.}}, {{L, h}}}}};
      for (const auto &[face, ends] : corners)
        {
          const fem::FramePolyline p = frame.inner_face_polyline(face);
          const unsigned int       axis =
            (face == fem::FrameFace::bottom || face == fem::FrameFace::top) ?
                    0 :
                    1;
          const double length = axis == 0 ? L : h;
          EXPECT_EQ(p.degree, degree);
          EXPECT_EQ(p.n_segments(), degree * std::lround(length / 0.002));
          EXPECT_EQ(p.positions, p.reference_positions); // at rest
          EXPECT_LT(max_difference({p.reference_positions.front()},
                                   {ends.first}),
                    1e-14);
          EXPECT_LT(max_difference({p.reference_positions.back()},
                                   {ends.second}),
                    1e-14);
          for (unsigned int k = 0; k < p.n_segments(); ++k)
            {
              EXPECT_GT(p.reference_positions[k + 1][axis],
                        p.reference_positions[k][axis]);
              EXPECT_EQ(p.reference_positions[k + 1][1 - axis],
                        p.reference_positions[k][1 - axis]);
            }
        }

      const fem::FramePolyline p =
        frame.inner_face_polyline(fem::FrameFace::bottom);
      ASSERT_EQ(p.element_coordinates.size(), degree + 1);
      if (degree == 3)
        {
          const double g = 0.5 * (1. - 1. / std::sqrt(5.));
          EXPECT_NEAR(p.element_coordinates[1], g, 1e-14);
          EXPECT_NEAR(p.element_coordinates[2], 1. - g, 1e-14);
          // The second point of element 1 sits at its Gauss–Lobatto point.
          EXPECT_NEAR(p.reference_positions[4][0], 0.002 + 0.002 * g, 1e-14);
          const fem::FaceCoordinate c = fem::face_coordinate(p, 4, 0.5);
          EXPECT_EQ(c.element, 1u);
          EXPECT_NEAR(c.xi, 0.5, 1e-14);
        }
      else
        {
          const fem::FaceCoordinate c = fem::face_coordinate(p, 5, 0.25);
          EXPECT_EQ(c.element, 2u);
          EXPECT_NEAR(c.xi, 0.625, 1e-14);
        }
    }
}

// Static top pressure p with cell pressure: the load cell (bottom) carries
// +p (L + 2 t_m) upwards; switching the top to displacement control at its
// current mean displacement and solving again changes nothing, and the top
// reaction is then the pressure's resultant −p (L + 2 t_m). A steel membrane
// keeps the frame well conditioned (see test_point_load.cc): forces to 1e-9.
// The displacements agree to the solver's round-off relative to the largest
// displacement u_max (the membranes' bulge): the residual ~ε‖K‖u_max acts
// on the top platen's soft sway mode, ~1e-9 u_max (measured): 1e-8 u_max.
TEST(Frame, SwitchToDisplacementControlKeepsTheState)
{
  fem::FrameParameters prm = coarse_frame();
  prm.integration          = fem::TimeIntegration::quasi_static;
  prm.membrane             = {2e11, 0.3, 7850.};
  fem::ElasticFrame frame(prm, MPI_COMM_SELF);
  const double      p = 2e5;
  frame.set_top_pressure(p);
  frame.set_cell_pressure(0.5 * p);
  frame.advance(1.);
  const double resultant = p * (L + 2 * t_m);
  EXPECT_NEAR(frame.reaction_force(fem::FrameFace::bottom)[1],
              resultant,
              1e-9 * resultant);
  EXPECT_NEAR(frame.reaction_force(fem::FrameFace::bottom)[0],
              0.,
              1e-9 * resultant);
  EXPECT_EQ(frame.reaction_force(fem::FrameFace::top)[1], -resultant);

  const double s = frame.top_displacement();
  EXPECT_LT(s, 0.);
  const auto before  = frame.inner_face_polyline(fem::FrameFace::top).positions;
  const auto left    = frame.inner_face_polyline(fem::FrameFace::left);
  const double u_max = max_difference(left.positions, left.reference_positions);
  frame.switch_top_to_displacement_control();
  EXPECT_EQ(frame.top_control(), fem::TopControl::displacement);
  frame.advance(1.);
  const auto after = frame.inner_face_polyline(fem::FrameFace::top).positions;
  EXPECT_LT(max_difference(before, after), 1e-8 * u_max);
  // The positions alone, as the coupler reads them each window.
  std::vector<std::array<double, 2>> positions(3);
  for (const fem::FrameFace face : {fem::FrameFace::top, fem::FrameFace::left})
    {
      frame.inner_face_positions(face, positions);
      EXPECT_EQ(positions, frame.inner_face_polyline(face).positions);
    }
  EXPECT_NEAR(frame.top_displacement(), s, 1e-12 * std::abs(s));
  EXPECT_NEAR(frame.reaction_force(fem::FrameFace::top)[1],
              -resultant,
              1e-9 * resultant);
  EXPECT_NEAR(frame.reaction_force(fem::FrameFace::bottom)[1],
              resultant,
              1e-9 * resultant);
}

// The deformed cell outlines of the pictures: one per cell with its
// material, 4 n points, counter-clockwise. With two points an edge they are
// the Q2 vertices and edge midpoints, support points: the points on the
// inner faces are the polylines' own (positions from the nodal values),
// to round-off. The undeformed frame gives the mesh itself.
TEST(Frame, DeformedCellOutlines)
{
  fem::FrameParameters prm = coarse_frame();
  prm.integration          = fem::TimeIntegration::quasi_static;
  // A steel membrane: the empty frame's membranes are unsupported beams.
  prm.membrane = {2e11, 0.3, 7850.};
  Triangulation<2> tria;
  fem::make_frame_mesh(tria, prm);
  std::map<unsigned int, unsigned int> n_cells;
  for (const auto &cell : tria.active_cell_iterators())
    ++n_cells[cell->material_id()];

  fem::ElasticFrame frame(prm, MPI_COMM_SELF);
  const auto        signed_area = [](const std::vector<Vec> &p) {
    double a = 0.;
    for (unsigned int i = 0; i < p.size(); ++i)
      {
        const Vec &u = p[i], &v = p[(i + 1) % p.size()];
        a += 0.5 * (u[0] * v[1] - v[0] * u[1]);
      }
    return a;
  };
  double area = 0.;
  for (const auto &outline : frame.deformed_cell_outlines(2))
    area += signed_area(outline.points);
  // The frame less its hole: (L + 2 t_m)(h + 2 t_p) − L h.
  const double full_area = (prm.width + 2 * prm.membrane_thickness) *
                             (prm.height + 2 * prm.platen_thickness) -
                           prm.width * prm.height;
  EXPECT_NEAR(area, full_area, 1e-12 * full_area);

  frame.set_top_pressure(2e5);
  frame.set_cell_pressure(1e5);
  frame.advance(1.);
  const auto outlines = frame.deformed_cell_outlines(2);
  std::map<unsigned int, unsigned int> n_outlines;
  std::vector<Vec>                     points;
  for (const auto &outline : outlines)
    {
      ++n_outlines[outline.material];
      ASSERT_EQ(outline.points.size(), 8u);
      EXPECT_GT(signed_area(outline.points), 0.);
      points.insert(points.end(), outline.points.begin(), outline.points.end());
    }
  EXPECT_EQ(n_outlines, n_cells);
  double u_max = 0., mismatch = 0.;
  for (const fem::FrameFace face : {fem::FrameFace::bottom,
                                    fem::FrameFace::top,
                                    fem::FrameFace::left,
                                    fem::FrameFace::right})
    {
      const auto polyline = frame.inner_face_polyline(face);
      u_max               = std::max(u_max,
                       max_difference(polyline.positions,
                                      polyline.reference_positions));
      for (const Vec &x : polyline.positions)
        {
          double nearest = 1e300;
          for (const Vec &y : points)
            nearest = std::min(nearest, std::hypot(x[0] - y[0], x[1] - y[1]));
          mismatch = std::max(mismatch, nearest);
        }
    }
  std::cout << "largest displacement of the inner faces " << u_max
            << " m; outline points off the polylines by " << mismatch << " m"
            << std::endl;
  EXPECT_GT(u_max, 1e-5);
  EXPECT_LT(mismatch, 1e-12 * u_max);
}

// Displacement control with s(t) = s0 (1 − cos ωt), a new value every step:
// one factorisation for all steps; a change of boundary-condition type
// (switch) or of Δt refactorises once. The mean top displacement is the
// prescribed value (1e-12); the Newmark velocity of the top follows
// s0 ω sin ωt to O((ωΔt)²) = 1e-3 relative (2%: measured below 0.2%).
TEST(Frame, FactorisedOncePerBoundaryConditionType)
{
  fem::FrameParameters prm = coarse_frame();
  prm.initial_top_control  = fem::TopControl::displacement;
  fem::ElasticFrame frame(prm, MPI_COMM_SELF);
  const double      s0 = 1e-4, omega = 2. * M_PI * 50., dt = 2e-4;
  add_loads(frame, 10.);
  frame.set_cell_pressure(1e4);
  for (unsigned int n = 1; n <= 25; ++n)
    {
      const double t = n * dt;
      frame.set_top_displacement(s0 * (1. - std::cos(omega * t)));
      frame.advance(dt);
      EXPECT_NEAR(frame.top_displacement(),
                  s0 * (1. - std::cos(omega * t)),
                  1e-12 * s0);
      if (n > 2)
        {
          EXPECT_NEAR(frame.top_velocity(),
                      s0 * omega * std::sin(omega * t),
                      0.02 * s0 * omega);
        }
    }
  EXPECT_EQ(frame.n_factorizations(), 1u);

  frame.switch_top_to_load_control();
  frame.advance(dt);
  frame.advance(dt);
  EXPECT_EQ(frame.n_factorizations(), 2u);
  frame.switch_top_to_displacement_control();
  frame.set_top_displacement(frame.top_displacement());
  frame.advance(dt);
  EXPECT_EQ(frame.n_factorizations(), 3u);
  frame.advance(0.5 * dt);
  EXPECT_EQ(frame.n_factorizations(), 4u);
}

// Undamped frame under grain-like loads, top in load control: kinetic +
// strain energy equals the work of the point loads (trapezoidal, exact for
// Newmark) to round-off, 1e-9 relative; point_load_sum() returns the
// forces added on a face.
TEST(Frame, EnergyBalanceAndLoadSums)
{
  fem::ElasticFrame frame(coarse_frame(), MPI_COMM_SELF);
  add_loads(frame, 50.);
  const Vec sum = frame.point_load_sum(fem::FrameFace::left);
  Vec       expected{{0., 0.}};
  for (unsigned int k = 1;
       k < frame.inner_face_polyline(fem::FrameFace::left).n_segments();
       k += 7)
    {
      expected[0] += 50. * std::sin(k);
      expected[1] += 50. * std::cos(k);
    }
  EXPECT_NEAR(sum[0], expected[0], 1e-12 * 50.);
  EXPECT_NEAR(sum[1], expected[1], 1e-12 * 50.);

  for (unsigned int n = 0; n < 40; ++n)
    frame.advance(1e-6);
  const double energy = frame.kinetic_energy() + frame.strain_energy();
  std::cout << "energy " << energy << " J/m, point-load work "
            << frame.point_load_work() << " J/m\n";
  EXPECT_GT(frame.kinetic_energy(), 0.);
  EXPECT_NEAR(energy, frame.point_load_work(), 1e-9 * energy);
  EXPECT_EQ(frame.point_load_work(), frame.external_work());
}

// A checkpoint taken after a switch to displacement control restores the run
// exactly: a fresh frame continued from the state gives the same polylines,
// top displacement and reactions as the original (same rank count, same
// operations: bitwise, tested to 1e-14), with the continuum platens and with
// the condensed ones (doc/design.md §2.7, "Condensed platens").
TEST(Frame, CheckpointRestoresTheRun)
{
  const auto run = frame_test::run_loaded_steps;
  for (const bool condensed : {false, true})
    {
      SCOPED_TRACE(condensed ? "condensed platens" : "continuum platens");
      fem::FrameParameters prm = coarse_frame();
      prm.rayleigh_stiffness   = 1e-7;
      prm.condensed_platens    = condensed;
      fem::ElasticFrame frame(prm, MPI_COMM_SELF);
      frame.set_cell_pressure(1e4);
      frame.set_top_pressure(2e4);
      run(frame, 0);
      frame.switch_top_to_displacement_control();
      run(frame, 5);
      const fem::FrameState state = frame.get_state();
      run(frame, 10);

      fem::ElasticFrame restored(prm, MPI_COMM_SELF);
      restored.set_state(state);
      EXPECT_EQ(restored.top_control(), fem::TopControl::displacement);
      EXPECT_EQ(restored.time(), state.body.time);
      run(restored, 10);
      for (const fem::FrameFace face :
           {fem::FrameFace::bottom, fem::FrameFace::left})
        {
          const auto a = frame.inner_face_polyline(face);
          const auto b = restored.inner_face_polyline(face);
          EXPECT_LE(max_difference(a.positions, b.positions), 1e-14 * 1e-3);
          EXPECT_LE(max_difference(a.velocities, b.velocities), 1e-14);
        }
      EXPECT_NEAR(restored.top_displacement(), frame.top_displacement(), 1e-20);
      const Vec r1 = frame.reaction_force(fem::FrameFace::bottom);
      const Vec r2 = restored.reaction_force(fem::FrameFace::bottom);
      EXPECT_NEAR(r1[1], r2[1], 1e-12 * std::abs(r1[1]));
      EXPECT_NEAR(frame.point_load_work(),
                  restored.point_load_work(),
                  1e-12 * std::abs(frame.point_load_work()));
    }
}

// set_rayleigh_damping() takes effect at the next step and leaves nothing of
// the old damping behind (the factorisation, the shift z and M w that the
// worker forms at the end of a step with springs): a frame whose α_K changes
// from 10⁻⁷ to 10⁻⁶ s after ten steps goes on as a frame built with 10⁻⁶ s
// and given the first one's state there (the same operations: bitwise,
// tested to 1e-14), with the continuum and the condensed platens. Kept at
// 10⁻⁷ s it moves elsewhere (measured: faces 1e-3 of the step's motion and
// more apart), and setting the same values again refactorises nothing.
TEST(Frame, NewDampingTakesEffectAtTheNextStep)
{
  const auto run = frame_test::run_loaded_steps;
  // Implicit springs on the bottom face, so that steps are deferred to the
  // worker (overlap solves).
  const auto add_springs = [](fem::ElasticFrame &frame) {
    const unsigned int n =
      frame.inner_face_polyline(fem::FrameFace::bottom).n_segments();
    for (unsigned int k = 2; k < n; k += 5)
      frame.add_point_spring(
        fem::FrameFace::bottom, k, 0.4, {{0., 1.}}, 2e7, 20., 1e-7, 0.);
  };
  for (const bool condensed : {false, true})
    {
      SCOPED_TRACE(condensed ? "condensed platens" : "continuum platens");
      fem::FrameParameters prm = coarse_frame();
      prm.rayleigh_stiffness   = 1e-7;
      prm.condensed_platens    = condensed;
      fem::ElasticFrame frame(prm, MPI_COMM_SELF);
      fem::ElasticFrame kept(prm, MPI_COMM_SELF);
      for (fem::ElasticFrame *f : {&frame, &kept})
        {
          f->set_cell_pressure(1e4);
          f->set_top_pressure(2e4);
          add_springs(*f);
          run(*f, 0);
          f->switch_top_to_displacement_control();
          run(*f, 5);
        }
      const fem::FrameState state = frame.get_state();
      const unsigned int    n     = frame.n_factorizations();
      frame.set_rayleigh_damping(0., 1e-6);
      EXPECT_EQ(frame.parameters().rayleigh_stiffness, 1e-6);
      run(frame, 10);
      EXPECT_EQ(frame.n_factorizations(), n + 1);
      kept.set_rayleigh_damping(0., 1e-7);
      run(kept, 10);
      EXPECT_EQ(kept.n_factorizations(), n);

      prm.rayleigh_stiffness = 1e-6;
      fem::ElasticFrame built(prm, MPI_COMM_SELF);
      add_springs(built);
      built.set_state(state);
      run(built, 10);
      double moved = 0.;
      for (const fem::FrameFace face :
           {fem::FrameFace::bottom, fem::FrameFace::left})
        {
          const auto a = frame.inner_face_polyline(face);
          const auto b = built.inner_face_polyline(face);
          const auto c = kept.inner_face_polyline(face);
          EXPECT_LE(max_difference(a.positions, b.positions), 1e-14 * 1e-3);
          EXPECT_LE(max_difference(a.velocities, b.velocities), 1e-14);
          moved = std::max(moved, max_difference(a.velocities, c.velocities));
        }
      std::cout << "velocity difference to the kept damping " << moved << " m/s"
                << std::endl;
      EXPECT_GT(moved, 1e-9);
      const Vec r1 = frame.reaction_force(fem::FrameFace::bottom);
      const Vec r2 = built.reaction_force(fem::FrameFace::bottom);
      EXPECT_NEAR(r1[1], r2[1], 1e-12 * std::abs(r1[1]));
    }
}

// write_output: VTU pieces with a PVD record of every time written, and
// HDF5 with an XDMF file listing each step.
TEST(Frame, OutputFiles)
{
  const std::string dir =
    std::string(DEMFEM_BINARY_DIR) + "/tests/fem/frame_output";
  std::filesystem::remove_all(dir);
  fem::ElasticFrame frame(coarse_frame(), MPI_COMM_SELF);
  frame.set_cell_pressure(1e4);
  frame.write_output(dir, 0, 0.);
  frame.advance(1e-5);
  frame.write_output(dir, 1, 1e-5);
  for (const std::string name : {"frame.pvd",
                                 "frame.xdmf",
                                 "frame_000000.pvtu",
                                 "frame_000001.pvtu",
                                 "frame_000001.h5"})
    EXPECT_TRUE(std::filesystem::exists(dir + "/" + name)) << name;

  const auto read = [](const std::string &path) {
    std::ifstream     in(path);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  };
  const std::string pvd = read(dir + "/frame.pvd");
  EXPECT_NE(pvd.find("frame_000000.pvtu"), std::string::npos);
  EXPECT_NE(pvd.find("frame_000001.pvtu"), std::string::npos);
  const std::string xdmf = read(dir + "/frame.xdmf");
  EXPECT_NE(xdmf.find("frame_000001.h5"), std::string::npos);
  EXPECT_NE(xdmf.find("von_mises"), std::string::npos);
  const std::string pvtu = read(dir + "/frame_000001.pvtu");
  for (const std::string field :
       {"displacement", "velocity", "sigma_xx", "von_mises", "material_id"})
    EXPECT_NE(pvtu.find(field), std::string::npos) << field;
}

// The platens' thickness (cases/README.md, "Platen thickness"): a platen is
// held on its outer face (the load cell; the top in displacement control),
// so the specimen's stress σ on its inner face only compresses it through
// its thickness. Its inner face then moves by ε_yy t_p, with ε_yy between
// the uniaxial plane-strain value σ (1 − ν²)/E (free ends) and the
// constrained one σ (1 + ν)(1 − 2ν)/((1 − ν) E) (no lateral strain): the
// frame of the default case, quasi-static, at t_p = 10 mm and at t_p = r =
// 1 mm, with σ = 100 kPa on both platens' inner faces. The mean vertical
// displacement of each face falls in that band to 1 % (measured: 1.07 of
// the constrained value at 10 mm, 0.997 at 1 mm, where the held face keeps
// the thin, wide platen from expanding sideways). The difference
// between the two thicknesses, per unit of stress, is what the thinner
// platen's compression changes in the loops: at the smallest stress
// amplitude of the default case (σ_a ≈ 10 kPa at s0 = 20 µm) it is below
// 10⁻⁴ of s0, so the few per cent the platen study measures are not the
// compression's.
TEST(Frame, PlatenThicknessMovesTheInnerFacesByItsCompressionOnly)
{
  const double sigma = 1e5, E = 200e9, nu = 0.3;
  const double uniaxial    = (1 - nu * nu) / E;
  const double constrained = (1 + nu) * (1 - 2 * nu) / ((1 - nu) * E);
  std::map<double, std::array<double, 2>> mean_uy;
  for (const double thickness : {0.01, 0.001})
    {
      fem::FrameParameters prm;
      prm.width               = 0.0155;
      prm.height              = 0.0681;
      prm.platen_thickness    = thickness;
      prm.platen_grading      = 2;
      prm.membrane            = {1e7, 0.49, 930.};
      prm.integration         = fem::TimeIntegration::quasi_static;
      prm.initial_top_control = fem::TopControl::displacement;
      prm.guided_top          = true;
      fem::ElasticFrame                   frame(prm, MPI_COMM_SELF);
      const std::array<fem::FrameFace, 2> platens = {
        {fem::FrameFace::bottom, fem::FrameFace::top}};
      for (const fem::FrameFace face : platens)
        {
          const auto  &p    = frame.inner_face_polyline(face);
          const double sign = face == fem::FrameFace::bottom ? -1. : 1.;
          for (unsigned int k = 0; k < p.n_segments(); ++k)
            {
              const double length =
                p.reference_positions[k + 1][0] - p.reference_positions[k][0];
              // Segments 2e and 2e + 1 halve element e: forces at t = 2/3
              // and 1/3 give its nodes the consistent loads of a uniform
              // traction, σ ℓ_e (1/6, 4/6, 1/6) (doc/design.md §2.8).
              frame.add_point_load(face,
                                   k,
                                   k % 2 == 0 ? 2. / 3. : 1. / 3.,
                                   {{0., sign * sigma * length}});
            }
        }
      frame.advance(1.);
      for (unsigned int f = 0; f < 2; ++f)
        {
          // The mean over the face, exact for the Q2 field: Simpson's rule
          // on each element's three points.
          const auto &p   = frame.inner_face_polyline(platens[f]);
          const auto  u_y = [&p](const unsigned int a) {
            return p.positions[a][1] - p.reference_positions[a][1];
          };
          double sum = 0., width = 0.;
          for (unsigned int k = 0; k + 1 < p.n_segments(); k += 2)
            {
              const double length =
                p.reference_positions[k + 2][0] - p.reference_positions[k][0];
              sum += length * (u_y(k) + 4 * u_y(k + 1) + u_y(k + 2)) / 6;
              width += length;
            }
          mean_uy[thickness][f] = sum / width;
          // Compression: the bottom face moves down, the top face up.
          const double compression =
            (f == 0 ? -1. : 1.) * mean_uy[thickness][f];
          std::cout << "t_p = " << thickness << " m, "
                    << (f == 0 ? "bottom" : "top") << " face: mean u_y "
                    << mean_uy[thickness][f] << " m, "
                    << compression / (sigma * thickness * uniaxial)
                    << " of the uniaxial, "
                    << compression / (sigma * thickness * constrained)
                    << " of the constrained compression\n";
          EXPECT_GT(compression, 0.99 * sigma * thickness * constrained);
          EXPECT_LT(compression, 1.01 * sigma * thickness * uniaxial);
        }
    }
  const double sigma_a = 1e4, s0 = 2e-5;
  for (unsigned int f = 0; f < 2; ++f)
    {
      const double change =
        std::abs(mean_uy[0.01][f] - mean_uy[0.001][f]) / sigma * sigma_a / s0;
      std::cout << "the change at the smallest amplitude: " << change
                << " of s0\n";
      EXPECT_LT(change, 1e-4);
    }
}

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
