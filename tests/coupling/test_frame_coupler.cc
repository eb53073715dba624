// The coupling layer (DESIGN.md §2.8): the FE frame's inner faces as DEM
// walls, consistent nodal loads of the grain contact forces, containment.

#include <deal.II/base/mpi.h>

#include <coupling/frame_coupler.h>

#include <gtest/gtest.h>

namespace
{
  fem::FrameParameters
  small_frame()
  {
    fem::FrameParameters f;
    f.width                    = 0.02;
    f.height                   = 0.04;
    f.max_inner_element_length = 0.002;
    return f;
  }
} // namespace


// The four walls lie on the undeformed inner faces, in frame_faces order,
// and close into the inner boundary polygon.
TEST(FrameCoupler, WallsAreTheInnerFaces)
{
  const fem::FrameParameters         f = small_frame();
  const coupling::CouplingParameters c;
  coupling::FrameCoupler             coupler(f, c, MPI_COMM_SELF);
  const std::vector<dem::Wall>       walls = coupler.walls();
  ASSERT_EQ(walls.size(), 4u);
  const double eps = 1e-15;
  EXPECT_NEAR(walls[0].points.front().x, 0., eps);
  EXPECT_NEAR(walls[0].points.back().x, f.width, eps);
  for (const dem::Vec2 &x : walls[0].points)
    EXPECT_NEAR(x.y, 0., eps);
  for (const dem::Vec2 &x : walls[1].points)
    EXPECT_NEAR(x.y, f.height, eps);
  for (const dem::Vec2 &x : walls[2].points)
    EXPECT_NEAR(x.x, 0., eps);
  for (const dem::Vec2 &x : walls[3].points)
    EXPECT_NEAR(x.x, f.width, eps);
  EXPECT_TRUE(
    coupling::point_in_polygon(coupling::inner_boundary_polygon(walls),
                               {0.5 * f.width, 0.5 * f.height}));
  EXPECT_FALSE(
    coupling::point_in_polygon(coupling::inner_boundary_polygon(walls),
                               {-1e-6, 0.5 * f.height}));
  EXPECT_FALSE(walls[0].rigid);
  EXPECT_TRUE(walls[0].tangential);  // platens with friction
  EXPECT_FALSE(walls[2].tangential); // membranes normal only
}


int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
