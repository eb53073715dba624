#ifndef cases_build_info_h
#define cases_build_info_h

#include <io/json_writer.h>

#include <string>
#include <vector>

namespace cases
{
  /**
   * What a user needs to reproduce a run (run.json, "build"): the code
   * version, how it was compiled, the libraries it was built against, the
   * instruction set it targets and the machine and parallelism it ran on.
   * README.md, "Reproducibility", says which of these the results depend on.
   */
  struct BuildInfo
  {
    /// The project version and the git commit of the sources at build time
    /// ("unknown" outside a checkout); `modified`: tracked files differed
    /// from that commit.
    std::string version, commit;
    bool        modified = false;
    std::string compiler, build_type;
    /// The project's compile flags and deal.II's, as the build passed them.
    std::string flags, deal_ii_flags;
    std::string deal_ii_version, trilinos_version, glibc_version;
    /// The instruction set the code was compiled for: the x86-64
    /// micro-architecture level (x86-64, x86-64-v2, -v3, -v4) and the
    /// extensions the compiler was allowed to use.
    std::string              target_level;
    std::vector<std::string> target_extensions;
    /// The instruction set of the pair kernels the run's DEM used
    /// (dem/kernel_set.h): "baseline" (the target's) or "avx2" (the AVX2
    /// copy of a build for the generic x86-64).
    std::string kernels;
    /// The vector extensions of the CPU that ran it.
    std::vector<std::string> cpu_extensions;
    /// The BLAS library loaded into the process (its path), if any.
    std::string blas;
    /// OpenMP threads and MPI ranks of the run.
    int threads = 1, mpi_ranks = 1;
  };

  /// The build and the running process.
  BuildInfo
  build_info();

  /// The build as the object "build" of a JSON file (run.json).
  void
  write_build_info(io::JsonWriter &json, const BuildInfo &info);
} // namespace cases

#endif
