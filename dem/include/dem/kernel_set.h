#ifndef dem_kernel_set_h
#define dem_kernel_set_h

#include <string>
#include <vector>

namespace dem
{
  /**
   * The instruction set of the particle-pair kernels a System runs
   * (README.md, "Reproducibility"). A build for the generic x86-64
   * (DEMFEM_NATIVE=OFF) carries the kernels twice: for its own instruction
   * set (SSE2) and for AVX2, which it runs on a CPU that has AVX2. Both are
   * the same source compiled without fused operations: they give the same
   * bits, and only the speed differs. Any other build (-march=native,
   * DEMFEM_MARCH) has the kernels of the instruction set it targets only.
   */
  enum class KernelSet
  {
    /// The kernels of the instruction set the build targets.
    baseline,
    /// The AVX2 copy of a generic x86-64 build.
    avx2
  };

  /// "baseline" or "avx2": the names the environment variable DEMFEM_KERNELS
  /// and run.json use.
  std::string
  to_string(KernelSet set);

  /// Whether this build has `set` and this CPU can run it.
  bool
  kernel_set_available(KernelSet set);

  /// The kernel sets this build has and this CPU can run, baseline first.
  std::vector<KernelSet>
  available_kernel_sets();

  /**
   * The kernel set in use: the pair kernels of the Systems built from now on
   * and portable::sincos_many from now on. The one select_kernel_set()
   * chose, else the one DEMFEM_KERNELS names (baseline or avx2), else the
   * fastest available. Throws dem::Error if DEMFEM_KERNELS names an unknown
   * set or one that this build or CPU lacks.
   */
  KernelSet
  selected_kernel_set();

  /// Makes `set` the one in use (selected_kernel_set()); throws dem::Error
  /// if it is not available (kernel_set_available()).
  void
  select_kernel_set(KernelSet set);
} // namespace dem

#endif
