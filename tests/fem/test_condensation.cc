// The condensed platens (doc/design.md §2.7, "Condensed platens"): which DOFs
// are condensed, the static response that is the continuum's exactly, the
// energy balance of the reduced dynamics, the dynamic response against the
// full continuum, and the errors for a boundary inside a condensed interior.
// (Checkpoints: Frame.CheckpointRestoresTheRun, test_frame.cc.)

#include <deal.II/base/mpi.h>
#include <deal.II/grid/tria.h>

#include <fem/elastic_body.h>
#include <fem/elastic_frame.h>
#include <fem/frame_ids.h>
#include <fem/frame_mesh.h>

#include <gtest/gtest.h>

#include "frame_test_support.h"

#include <cmath>
#include <iostream>
#include <string>

using namespace dealii;

namespace
{
  using frame_test::add_loads;
  using frame_test::faces;
  using frame_test::max_difference;
  using frame_test::Vec;

  // 2 mm elements, equal platen rows (as test_frame.cc).
  fem::FrameParameters
  coarse_frame(const bool condensed)
  {
    fem::FrameParameters prm;
    prm.max_inner_element_length = 0.002;
    prm.condensed_platens        = condensed;
    return prm;
  }

  // The largest displacement of the inner faces, and the largest difference
  // between two frames' inner faces.
  double
  largest_displacement(const fem::ElasticFrame &frame)
  {
    double u = 0.;
    for (const fem::FrameFace face : faces)
      {
        const fem::FramePolyline p = frame.inner_face_polyline(face);
        u = std::max(u, max_difference(p.positions, p.reference_positions));
      }
    return u;
  }

  double
  largest_difference(const fem::ElasticFrame &a, const fem::ElasticFrame &b)
  {
    double d = 0.;
    for (const fem::FrameFace face : faces)
      d = std::max(d,
                   max_difference(a.inner_face_polyline(face).positions,
                                  b.inner_face_polyline(face).positions));
    return d;
  }
} // namespace

// The platens' DOFs off their inner and outer faces and off the membranes'
// ends: (2 n_p − 1) node rows of 2 (2 n_m + n_x) + 1 nodes in each platen for
// Q2, two components. 40 mm wide, 1 mm membranes, 10 mm platens in 2 mm
// rows: n_x = 20, n_m = 1, n_p = 5, 2 · 9 · 45 · 2 = 1620.
TEST(Condensation, TheInteriorsOfThePlatensAreCondensed)
{
  const fem::ElasticFrame continuum(coarse_frame(false), MPI_COMM_SELF);
  const fem::ElasticFrame condensed(coarse_frame(true), MPI_COMM_SELF);
  EXPECT_EQ(continuum.n_condensed_dofs(), 0u);
  EXPECT_EQ(condensed.n_condensed_dofs(), 1620u);
  EXPECT_EQ(condensed.n_dofs(), continuum.n_dofs());
}

// Static condensation is exact for statics: under top and cell pressure and
// grain-like point loads the condensed frame's inner faces, its bottom
// reaction, strain energy and cell outlines (the platens' interiors rebuilt
// from u_c = T u_b) are the continuum's to round-off. A steel membrane and
// the guided top platen keep the frame well conditioned (unguided, the top
// platen's sway mode amplifies the round-off of either solve to ~2e-8 of the
// largest displacement): the displacements agree to 8e-11 of the largest
// (measured), bounded at 1e-9; the reaction and the energy to 1e-9
// relative.
TEST(Condensation, StaticResponseIsTheContinuums)
{
  const auto loaded = [](const bool condensed) {
    fem::FrameParameters prm = coarse_frame(condensed);
    prm.integration          = fem::TimeIntegration::quasi_static;
    prm.membrane             = {2e11, 0.3, 7850.};
    prm.guided_top           = true;
    ;
    auto frame = std::make_unique<fem::ElasticFrame>(prm, MPI_COMM_SELF);
    frame->set_top_pressure(2e5);
    frame->set_cell_pressure(1e5);
    add_loads(*frame, 500.);
    frame->advance(1.);
    return frame;
  };
  const auto   continuum = loaded(false);
  const auto   condensed = loaded(true);
  const double u_max     = largest_displacement(*continuum);
  const double d_faces   = largest_difference(*continuum, *condensed);
  std::cout << "largest displacement " << u_max << " m, difference " << d_faces
            << " m\n";
  EXPECT_GT(u_max, 0.);
  EXPECT_LE(d_faces, 1e-9 * u_max);
  for (const fem::FrameFace face : {fem::FrameFace::bottom})
    {
      const Vec    a = continuum->reaction_force(face);
      const Vec    b = condensed->reaction_force(face);
      const double r = std::hypot(a[0], a[1]);
      EXPECT_NEAR(a[0], b[0], 1e-9 * r);
      EXPECT_NEAR(a[1], b[1], 1e-9 * r);
    }
  EXPECT_NEAR(condensed->strain_energy(),
              continuum->strain_energy(),
              1e-9 * continuum->strain_energy());

  const auto outlines_a = continuum->deformed_cell_outlines(3);
  const auto outlines_b = condensed->deformed_cell_outlines(3);
  ASSERT_EQ(outlines_a.size(), outlines_b.size());
  double d_cells = 0.;
  for (unsigned int c = 0; c < outlines_a.size(); ++c)
    d_cells =
      std::max(d_cells,
               max_difference(outlines_a[c].points, outlines_b[c].points));
  EXPECT_LE(d_cells, 1e-9 * u_max);
}

// The reduced body is linear elastodynamics too, and Newmark's average
// acceleration conserves its energy: undamped, top in load control, kinetic
// + strain energy equals the work of the point loads to round-off (1e-9
// relative, as the continuum's in test_frame.cc).
TEST(Condensation, EnergyBalanceOfTheReducedDynamics)
{
  fem::ElasticFrame frame(coarse_frame(true), MPI_COMM_SELF);
  add_loads(frame, 50.);
  for (unsigned int n = 0; n < 40; ++n)
    frame.advance(1e-6);
  const double energy = frame.kinetic_energy() + frame.strain_energy();
  EXPECT_GT(frame.kinetic_energy(), 0.);
  EXPECT_NEAR(energy, frame.point_load_work(), 1e-9 * energy);
}

// Against the full continuum in the dynamics of the coupled model: the
// latex membrane of the default case (E = 10 MPa), cell and top pressure,
// grain-like loads that change every step, the top switched to
// displacement control and driven; 400 steps of 1 µs. The platens' lowest
// modes (near 100 kHz) lie far above what the loads excite, so their static
// modes carry the response: the inner faces differ by 3.4e-8 of the largest
// displacement (measured), bounded at 3e-7. The bottom reaction (the load
// cell) holds the bottom platen's inertia, which the condensed mass
// M̃ = PᵀMP spreads by the static modes: 7.1e-5 relative (measured),
// bounded at 5e-4.
TEST(Condensation, DynamicResponseAgreesWithTheContinuum)
{
  const auto run = [](const bool condensed) {
    fem::FrameParameters prm = coarse_frame(condensed);
    prm.membrane             = {1e7, 0.49, 930.};
    prm.rayleigh_stiffness   = 1e-6;
    auto frame = std::make_unique<fem::ElasticFrame>(prm, MPI_COMM_SELF);
    frame->set_cell_pressure(1e5);
    frame->set_top_pressure(1e5);
    for (unsigned int n = 0; n < 400; ++n)
      {
        if (n == 200)
          frame->switch_top_to_displacement_control();
        if (n >= 200)
          frame->set_top_displacement(frame->top_displacement() - 1e-8);
        frame->clear_point_loads();
        add_loads(*frame, 20. * (1. + std::sin(0.05 * n)));
        frame->advance(1e-6);
      }
    return frame;
  };
  const auto   continuum = run(false);
  const auto   condensed = run(true);
  const double u_max     = largest_displacement(*continuum);
  const double d         = largest_difference(*continuum, *condensed);
  const Vec    r_a       = continuum->reaction_force(fem::FrameFace::bottom);
  const Vec    r_b       = condensed->reaction_force(fem::FrameFace::bottom);
  std::cout << "largest displacement " << u_max << " m, difference " << d
            << " m (" << d / u_max << "); bottom reaction " << r_a[1]
            << " against " << r_b[1] << " N/m ("
            << std::abs(r_b[1] / r_a[1] - 1.) << ")\n";
  EXPECT_GT(u_max, 0.);
  EXPECT_LE(d, 3e-7 * u_max);
  EXPECT_NEAR(r_b[1], r_a[1], 5e-4 * std::abs(r_a[1]));
}

// A prescribed displacement or a polyline inside a condensed interior is a
// clear error that names the boundary and the parameter.
TEST(Condensation, ABoundaryInsideACondensedInteriorIsAClearError)
{
  fem::FrameParameters frame = coarse_frame(false);
  Triangulation<2>     tria;
  fem::make_frame_mesh(tria, frame);
  fem::ElasticBodyParameters prm;
  prm.materials           = {{fem::frame_ids::platen, frame.platen},
                             {fem::frame_ids::membrane, frame.membrane}};
  prm.condensed_materials = {fem::frame_ids::platen};
  prm.retained_boundaries = {fem::frame_ids::bottom_inner,
                             fem::frame_ids::top_inner};
  fem::ElasticBody<2> body(tria, prm, MPI_COMM_SELF);
  EXPECT_GT(body.n_condensed_dofs(), 0u);
  const auto message = [](const auto &call) {
    try
      {
        call();
      }
    catch (const std::exception &e)
      {
        return std::string(e.what());
      }
    return std::string();
  };
  const std::string dirichlet = message([&]() {
    body.add_dirichlet_boundary(fem::frame_ids::bottom, ComponentMask(2, true));
  });
  EXPECT_NE(dirichlet.find("boundary 4"), std::string::npos) << dirichlet;
  EXPECT_NE(dirichlet.find("condensed_materials"), std::string::npos);
  const std::string polyline =
    message([&]() { body.add_boundary_polyline(fem::frame_ids::top, 0); });
  EXPECT_NE(polyline.find("polyline of boundary 5"), std::string::npos)
    << polyline;
  // The retained faces take both.
  EXPECT_EQ(message([&]() {
              body.add_dirichlet_boundary(fem::frame_ids::bottom_inner,
                                          ComponentMask(2, true));
            }),
            "");
  EXPECT_EQ(message([&]() {
              body.add_boundary_polyline(fem::frame_ids::top_inner, 0);
            }),
            "");
}



int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
