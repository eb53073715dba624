#ifndef tests_fem_frame_test_support_h
#define tests_fem_frame_test_support_h

// What the frame tests share (test_frame.cc, test_condensation.cc): the
// largest distance between two point lists, grain-like loads on the four
// inner faces, and the short loaded run of the checkpoint tests.

#include <fem/elastic_frame.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

namespace frame_test
{
  using Vec = std::array<double, 2>;

  inline double
  max_difference(const std::vector<Vec> &a, const std::vector<Vec> &b)
  {
    double d = 0.;
    for (unsigned int i = 0; i < a.size(); ++i)
      d = std::max(d, std::hypot(a[i][0] - b[i][0], a[i][1] - b[i][1]));
    return d;
  }

  constexpr fem::FrameFace faces[] = {fem::FrameFace::bottom,
                                      fem::FrameFace::top,
                                      fem::FrameFace::left,
                                      fem::FrameFace::right};

  /// Point loads (scale sin k, scale cos k) at t = 0.3 of every seventh
  /// segment k of each inner face.
  inline void
  add_loads(fem::ElasticFrame &frame, const double scale)
  {
    for (const fem::FrameFace face : faces)
      {
        const unsigned int n = frame.inner_face_polyline(face).n_segments();
        for (unsigned int k = 1; k < n; k += 7)
          frame.add_point_load(face,
                               k,
                               0.3,
                               {{scale * std::sin(k), scale * std::cos(k)}});
      }
  }

  /// Steps n0 … n0 + 4 of 10 µs, new loads every step and, in displacement
  /// control, the top lowered to −10⁻⁶ n.
  inline void
  run_loaded_steps(fem::ElasticFrame &frame, const unsigned int n0)
  {
    for (unsigned int n = n0; n < n0 + 5; ++n)
      {
        frame.clear_point_loads();
        add_loads(frame, 20. + n);
        if (frame.top_control() == fem::TopControl::displacement)
          frame.set_top_displacement(-1e-6 * n);
        frame.advance(1e-5);
      }
  }
} // namespace frame_test

#endif
