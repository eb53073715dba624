#include <dem/material.h>
#include <dem/time_step.h>

#include <gtest/gtest.h>

// Rayleigh time step of a glass disk, R = 0.01 m
// (doc/verification.md §5: 1.2928e-5 s).
TEST(TimeStep, RayleighGlass)
{
  dem::Material glass;
  glass.density       = 2800;
  glass.young_modulus = 48e9;
  glass.poisson_ratio = 0.2;
  const double dt     = dem::rayleigh_time_step(0.01,
                                            glass.density,
                                            glass.shear_modulus(),
                                            glass.poisson_ratio);
  EXPECT_NEAR(dt, 1.2928e-5, 1e-9);
}
