// The instruction sets of the pair kernels (dem/kernel_set.h): the AVX2
// copy of a build for the generic x86-64 gives the bits of its baseline
// kernels, and a set the build or CPU lacks is a clear error.
#include <dem/exceptions.h>
#include <dem/kernel_set.h>
#include <dem/system.h>

#include <gtest/gtest.h>

#include "dem_test_helpers.h"

#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

namespace
{
  struct State
  {
    dem::ParticleStore particles;
    std::size_t        contacts = 0, full_solves = 0;
  };

  // The paper's lattice (24 × 32 sites, half the site pairs ellipses) falling
  // from its initial state under gravity for 3000 steps, frictional and
  // damped: many normals turn, so the tracked pairs take every form of the
  // tracking step and the full solve (counted once, with one material:
  // 2.5·10⁴ blocks ran both forms vectorised and 5·10³ turning pairs took
  // the two steps one at a time in those steps); then 1000 steps settling. With
  // two materials the laws read the per-pair table.
  State
  falling_lattice(const dem::KernelSet set, const bool two_materials)
  {
    dem::select_kernel_set(set);
    dem::System system =
      dem_test::falling_half_ellipse_lattice(24, 32, two_materials);
    // The most pairs a step left to the full solve, every 10 steps.
    std::size_t full_solves = 0;
    for (int k = 0; k < 300; ++k)
      {
        system.advance(10);
        full_solves = std::max(full_solves, system.n_full_geometry_solves());
      }
    system.advance(1000);
    return {system.particles(), system.n_contacts(), full_solves};
  }
} // namespace

// Both kernel sets run the same source without fused operations (README.md,
// "Reproducibility"): every position, velocity, orientation and force is the
// same double. Runs only where the AVX2 copy exists (a build for the generic
// x86-64 on a CPU with AVX2); GenericBuildGivesTheSameBits builds one and
// runs this test there.
TEST(KernelSet, Avx2KernelsGiveTheBaselineBits)
{
  if (!dem::kernel_set_available(dem::KernelSet::avx2))
    GTEST_SKIP() << "no AVX2 kernels in this build or on this CPU (they "
                    "come with -DDEMFEM_NATIVE=OFF on a CPU with AVX2)";
  const dem::KernelSet before = dem::selected_kernel_set();
  for (const bool two_materials : {false, true})
    {
      const State baseline =
        falling_lattice(dem::KernelSet::baseline, two_materials);
      const State avx2 = falling_lattice(dem::KernelSet::avx2, two_materials);
      // The specimen did what the test needs: contacts, and pairs the
      // tracking step left to the full solve.
      std::printf("%s: %zu contacts; at most %zu pairs a step took the "
                  "full solve\n",
                  two_materials ? "two materials" : "one material",
                  baseline.contacts,
                  baseline.full_solves);
      EXPECT_GT(baseline.contacts, 500u);
      EXPECT_GT(baseline.full_solves, 0u);
      EXPECT_EQ(baseline.contacts, avx2.contacts);
      EXPECT_EQ(baseline.full_solves, avx2.full_solves);
      const dem::ParticleStore &a = baseline.particles;
      const dem::ParticleStore &b = avx2.particles;
      ASSERT_EQ(a.size(), b.size());
      EXPECT_EQ(a.id, b.id);
      EXPECT_EQ(a.x, b.x);
      EXPECT_EQ(a.y, b.y);
      EXPECT_EQ(a.theta, b.theta);
      EXPECT_EQ(a.vx, b.vx);
      EXPECT_EQ(a.vy, b.vy);
      EXPECT_EQ(a.omega, b.omega);
      EXPECT_EQ(a.fx, b.fx);
      EXPECT_EQ(a.fy, b.fy);
      EXPECT_EQ(a.torque, b.torque);
    }
  dem::select_kernel_set(before);
}

// Every build has the baseline kernels; a set it lacks cannot be chosen, and
// the error says which and where they come from.
TEST(KernelSet, AMissingSetIsAClearError)
{
  const dem::KernelSet              before = dem::selected_kernel_set();
  const std::vector<dem::KernelSet> sets   = dem::available_kernel_sets();
  ASSERT_FALSE(sets.empty());
  EXPECT_EQ(sets.front(), dem::KernelSet::baseline);
  EXPECT_TRUE(dem::kernel_set_available(dem::KernelSet::baseline));
  for (const dem::KernelSet set :
       {dem::KernelSet::baseline, dem::KernelSet::avx2})
    if (dem::kernel_set_available(set))
      {
        dem::select_kernel_set(set);
        EXPECT_EQ(dem::selected_kernel_set(), set);
      }
    else
      {
        const dem::KernelSet current = dem::selected_kernel_set();
        try
          {
            dem::select_kernel_set(set);
            ADD_FAILURE() << dem::to_string(set) << " was accepted";
          }
        catch (const dem::Error &e)
          {
            const std::string message = e.what();
            EXPECT_NE(message.find(dem::to_string(set)), std::string::npos)
              << message;
            EXPECT_NE(message.find("not available"), std::string::npos)
              << message;
          }
        EXPECT_EQ(dem::selected_kernel_set(), current);
      }
  EXPECT_EQ(dem::to_string(dem::KernelSet::baseline), "baseline");
  EXPECT_EQ(dem::to_string(dem::KernelSet::avx2), "avx2");
  dem::select_kernel_set(before);
}
