// The loop helpers of the DEM core's System (system_internals.h): each runs
// a loop body on threads only above a size, since entering an OpenMP region
// costs about a microsecond even on one thread (libgomp sets up a team for
// it): a step of 75 particles ran about 45 % faster without them (bench_dem,
// lattice50). Each thread takes its own copy of the body, and the serial
// branch one of its own: loads through a shared closure keep a loop scalar.
//
// No include guard: system_internals.h includes it with DEM_KERNEL_NAME(n)
// defined as n, and pair_forces.cc once more inside its AVX2 region with
// n_avx2, so that the AVX2 kernels' always-inlined bodies run in helpers of
// their own instruction set (pair_kernels.h).
#ifndef DEM_KERNEL_NAME
#  error "loop_helpers.h needs DEM_KERNEL_NAME (see system_internals.h)"
#endif

#include <algorithm>
#include <cstddef>

namespace dem
{
  namespace system_internals
  {
    /// body(k) for k in [0, n), in an OpenMP loop when `parallel`.
    template <typename Body>
    inline void
    DEM_KERNEL_NAME(for_each_index)(const std::size_t n,
                                    const bool        parallel,
                                    Body              body)
    {
      if (parallel)
        {
#pragma omp parallel for schedule(static) firstprivate(body)
          for (std::size_t k = 0; k < n; ++k)
            body(k);
        }
      else
        {
          const Body own = body;
          for (std::size_t k = 0; k < n; ++k)
            own(k);
        }
    }

    /// The largest of 0 and body(k) over k in [0, n), in an OpenMP loop
    /// when `parallel`.
    template <typename Body>
    inline double
    DEM_KERNEL_NAME(max_over)(const std::size_t n,
                              const bool        parallel,
                              Body              body)
    {
      double largest = 0;
      if (parallel)
        {
#pragma omp parallel for schedule(static) firstprivate(body) \
  reduction(max                                              \
            : largest)
          for (std::size_t k = 0; k < n; ++k)
            largest = std::max(largest, body(k));
        }
      else
        {
          const Body own = body;
          for (std::size_t k = 0; k < n; ++k)
            largest = std::max(largest, own(k));
        }
      return largest;
    }

    /// max_over, vectorised.
    template <typename Body>
    [[gnu::always_inline]] inline double
    DEM_KERNEL_NAME(simd_max_over)(const std::size_t n,
                                   const bool        parallel,
                                   Body              body)
    {
      double largest = 0;
      if (parallel)
        {
#pragma omp parallel for simd schedule(static) firstprivate(body) \
  reduction(max                                                   \
            : largest)
          for (std::size_t k = 0; k < n; ++k)
            largest = std::max(largest, body(k));
        }
      else
        {
          const Body own = body;
#pragma omp simd              reduction(max : largest)
          for (std::size_t k = 0; k < n; ++k)
            largest = std::max(largest, own(k));
        }
      return largest;
                 }


                 /// body(k) for k in [0, n), vectorised, in an OpenMP loop when
                 /// `parallel`.
                 template <typename Body>
                 [[gnu::always_inline]] inline void
                 DEM_KERNEL_NAME(simd_for_each_index)(const std::size_t n,
                                         const bool        parallel,
                                         Body              body)
                 {
                   if (parallel)
        {
#pragma omp parallel for simd schedule(static) firstprivate(body)
          for (std::size_t k = 0; k < n; ++k)
            body(k);
        }
      else
        {
                       const Body own = body;
#pragma omp simd
          for (std::size_t k = 0; k < n; ++k)
            own(k);
        }
    }
  } // namespace system_internals
} // namespace dem
