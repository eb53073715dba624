// Shared set-up of the coupling tests: a small frame and the coupler's
// material indices.
#ifndef tests_coupling_coupling_test_support_h
#define tests_coupling_coupling_test_support_h

#include <coupling/frame_coupler.h>

namespace test_support
{
  /// A 20 mm × 40 mm frame with 2 mm Q2 elements along the inner faces.
  inline fem::FrameParameters
  small_frame()
  {
    fem::FrameParameters f;
    f.width                    = 0.02;
    f.height                   = 0.04;
    f.max_inner_element_length = 0.002;
    f.degree                   = 2;
    return f;
  }

  /// m = 4; DEM materials 1 (platens) and 2 (membranes).
  inline coupling::CouplingParameters
  coupling_parameters()
  {
    coupling::CouplingParameters c;
    c.sub_steps         = 4;
    c.platen_material   = 1;
    c.membrane_material = 2;
    return c;
  }
} // namespace test_support

#endif
