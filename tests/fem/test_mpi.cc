// Issue point 6: the same frame problem on one rank and on all ranks of
// MPI_COMM_WORLD gives the same result. Run by ctest on one rank (a
// self-check) and with `mpirun -np 2` (fem_mpi_two_ranks): every rank solves
// the problem alone on MPI_COMM_SELF, then all ranks solve it together, and
// the rank-independent states are compared. No files: safe under ctest -j.

#include <deal.II/base/mpi.h>

#include <fem/elastic_frame.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>

namespace
{
  fem::FrameParameters
  parameters()
  {
    fem::FrameParameters prm;
    prm.max_inner_element_length = 0.002;
    prm.rayleigh_stiffness       = 1e-7;
    return prm;
  }

  // Consolidation under top and cell pressure with grain-like point loads,
  // then displacement control with a moving top: every kind of boundary
  // condition, load and switch the coupling uses.
  void
  run(fem::ElasticFrame &frame,
      const unsigned int first,
      const unsigned int last)
  {
    for (unsigned int n = first; n < last; ++n)
      {
        if (n == 6)
          frame.switch_top_to_displacement_control();
        frame.clear_point_loads();
        for (const fem::FrameFace face : {fem::FrameFace::bottom,
                                          fem::FrameFace::top,
                                          fem::FrameFace::left,
                                          fem::FrameFace::right})
          {
            const unsigned int n_segments =
              frame.inner_face_polyline(face).n_segments();
            for (unsigned int k = n % 5; k < n_segments; k += 5)
              frame.add_point_load(
                face, k, 0.37, {{30. * std::sin(k + n), 40. * std::cos(k)}});
          }
        if (frame.top_control() == fem::TopControl::displacement)
          frame.set_top_displacement(frame.top_displacement() - 1e-7);
        frame.advance(2e-6);
      }
  }

  fem::ElasticFrame &
  setup(fem::ElasticFrame &frame)
  {
    frame.set_cell_pressure(5e4);
    frame.set_top_pressure(8e4);
    return frame;
  }

  // max |a − b| / max |a|
  double
  relative_difference(const std::vector<double> &a,
                      const std::vector<double> &b)
  {
    EXPECT_EQ(a.size(), b.size());
    double diff = 0., scale = 0.;
    for (unsigned int i = 0; i < a.size(); ++i)
      {
        diff  = std::max(diff, std::abs(a[i] - b[i]));
        scale = std::max(scale, std::abs(a[i]));
      }
    return diff / scale;
  }
} // namespace

// Different partitions change the DOF numbering and the order of floating
// point sums: the results agree to round-off of a direct solve (~1e-14
// relative here), required to 1e-10.
TEST(Mpi, OneRankAndAllRanksAgree)
{
  const unsigned int n_ranks =
    dealii::Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD);
  fem::ElasticFrame alone(parameters(), MPI_COMM_SELF);
  fem::ElasticFrame together(parameters(), MPI_COMM_WORLD);
  EXPECT_EQ(alone.n_dofs(), together.n_dofs());
  run(setup(alone), 0, 12);
  run(setup(together), 0, 12);

  const fem::FrameState a = alone.get_state();
  const fem::FrameState b = together.get_state();
  const double          du =
    relative_difference(a.body.displacement, b.body.displacement);
  const double dv = relative_difference(a.body.velocity, b.body.velocity);
  const double da =
    relative_difference(a.body.acceleration, b.body.acceleration);
  std::cout << n_ranks << " ranks against 1: relative differences u " << du
            << ", v " << dv << ", a " << da << '\n';
  EXPECT_LT(du, 1e-10);
  EXPECT_LT(dv, 1e-10);
  EXPECT_LT(da, 1e-10);
  EXPECT_EQ(a.top_control, fem::TopControl::displacement);
  EXPECT_EQ(b.top_control, fem::TopControl::displacement);
  EXPECT_NEAR(a.top_displacement,
              b.top_displacement,
              1e-10 * std::abs(a.top_displacement));

  // What the coupling reads: polylines, reactions, energies.
  const auto pa = alone.inner_face_polyline(fem::FrameFace::left);
  const auto pb = together.inner_face_polyline(fem::FrameFace::left);
  ASSERT_EQ(pa.positions.size(), pb.positions.size());
  double u_max = 0.;
  for (unsigned int i = 0; i < pa.positions.size(); ++i)
    u_max =
      std::max({u_max,
                std::abs(pa.positions[i][0] - pa.reference_positions[i][0]),
                std::abs(pa.positions[i][1] - pa.reference_positions[i][1])});
  for (unsigned int i = 0; i < pa.positions.size(); ++i)
    for (unsigned int c = 0; c < 2; ++c)
      {
        EXPECT_NEAR(pa.positions[i][c], pb.positions[i][c], 1e-10 * u_max);
        EXPECT_NEAR(pa.velocities[i][c],
                    pb.velocities[i][c],
                    1e-10 * u_max / 2e-6);
        EXPECT_EQ(pa.reference_positions[i][c], pb.reference_positions[i][c]);
      }
  for (const fem::FrameFace face :
       {fem::FrameFace::bottom, fem::FrameFace::top})
    {
      const auto ra = alone.reaction_force(face);
      const auto rb = together.reaction_force(face);
      EXPECT_NEAR(ra[1], rb[1], 1e-10 * std::abs(ra[1]));
    }
  EXPECT_NEAR(alone.kinetic_energy(),
              together.kinetic_energy(),
              1e-10 * alone.kinetic_energy());
  EXPECT_NEAR(alone.strain_energy(),
              together.strain_energy(),
              1e-10 * alone.strain_energy());
}

// A checkpoint written on all ranks continues on one rank (and back): the
// state's order does not depend on the partition.
TEST(Mpi, CheckpointMovesBetweenRankCounts)
{
  fem::ElasticFrame together(parameters(), MPI_COMM_WORLD);
  run(setup(together), 0, 8);
  fem::ElasticFrame alone(parameters(), MPI_COMM_SELF);
  alone.set_state(together.get_state());
  run(alone, 8, 12);
  run(together, 8, 12);
  const double du = relative_difference(alone.get_state().body.displacement,
                                        together.get_state().body.displacement);
  EXPECT_LT(du, 1e-10);
}

// Parallel output (VTU pieces per rank, one HDF5 file) in a directory of its
// own per rank count.
TEST(Mpi, ParallelOutput)
{
  const unsigned int n_ranks =
    dealii::Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD);
  const std::string dir = std::string(DEMFEM_BINARY_DIR) +
                          "/tests/fem/mpi_output_np" + std::to_string(n_ranks);
  fem::ElasticFrame frame(parameters(), MPI_COMM_WORLD);
  run(setup(frame), 0, 2);
  frame.write_output(dir, 3, frame.time());
  MPI_Barrier(MPI_COMM_WORLD);
  EXPECT_TRUE(std::filesystem::exists(dir + "/frame_000003.h5"));
  EXPECT_TRUE(std::filesystem::exists(dir + "/frame.xdmf"));
  EXPECT_TRUE(std::filesystem::exists(dir + "/frame.pvd"));
  EXPECT_TRUE(std::filesystem::exists(dir + "/frame_000003.pvtu"));
  // One VTU piece per rank: the mesh is shared, the cells are partitioned.
  std::ifstream     pvtu(dir + "/frame_000003.pvtu");
  const std::string text((std::istreambuf_iterator<char>(pvtu)),
                         std::istreambuf_iterator<char>());
  unsigned int      n_pieces = 0;
  for (std::size_t i = text.find("<Piece"); i != std::string::npos;
       i             = text.find("<Piece", i + 1))
    ++n_pieces;
  EXPECT_EQ(n_pieces, n_ranks);
}

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
