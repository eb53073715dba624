#include <deal.II/base/config.h>

#include <cases/build_info.h>
#include <dem/kernel_set.h>

#include <Trilinos_version.h>
#include <gnu/libc-version.h>
#include <mpi.h>
#include <omp.h>

#include <fstream>

namespace cases
{
  // Written at build time by cases/build_commit.cmake.
  extern const char *const build_commit;
  extern const bool        build_modified;

  namespace
  {
    /// The extensions the compiler targets, from its predefined macros.
    std::vector<std::string>
    target_extensions()
    {
      std::vector<std::string> list;
#if defined(__x86_64__)
      list.push_back("sse2");
#endif
#if defined(__SSE3__)
      list.push_back("sse3");
#endif
#if defined(__SSSE3__)
      list.push_back("ssse3");
#endif
#if defined(__SSE4_1__)
      list.push_back("sse4.1");
#endif
#if defined(__SSE4_2__)
      list.push_back("sse4.2");
#endif
#if defined(__AVX__)
      list.push_back("avx");
#endif
#if defined(__AVX2__)
      list.push_back("avx2");
#endif
#if defined(__FMA__)
      list.push_back("fma");
#endif
#if defined(__AVX512F__)
      list.push_back("avx512f");
#endif
#if defined(__AVX512VL__)
      list.push_back("avx512vl");
#endif
#if defined(__AVX512DQ__)
      list.push_back("avx512dq");
#endif
#if defined(__AVX512BW__)
      list.push_back("avx512bw");
#endif
      return list;
    }

    std::string
    target_level()
    {
#if defined(__AVX512F__) && defined(__AVX512VL__) && defined(__AVX512BW__) && \
  defined(__AVX512DQ__)
      return "x86-64-v4";
#elif defined(__AVX2__) && defined(__FMA__)
      return "x86-64-v3";
#elif defined(__SSE4_2__) && defined(__POPCNT__)
      return "x86-64-v2";
#elif defined(__x86_64__)
      return "x86-64";
#else
      return "not x86-64";
#endif
    }

    std::vector<std::string>
    cpu_extensions()
    {
      std::vector<std::string> list;
#if defined(__x86_64__) && defined(__GNUC__)
      __builtin_cpu_init();
      const char *names[] = {"sse4.2",
                             "avx",
                             "avx2",
                             "fma",
                             "avx512f",
                             "avx512vl",
                             "avx512dq",
                             "avx512bw"};
      const bool  has[]   = {__builtin_cpu_supports("sse4.2") != 0,
                             __builtin_cpu_supports("avx") != 0,
                             __builtin_cpu_supports("avx2") != 0,
                             __builtin_cpu_supports("fma") != 0,
                             __builtin_cpu_supports("avx512f") != 0,
                             __builtin_cpu_supports("avx512vl") != 0,
                             __builtin_cpu_supports("avx512dq") != 0,
                             __builtin_cpu_supports("avx512bw") != 0};
      for (std::size_t k = 0; k < sizeof(has) / sizeof(has[0]); ++k)
        if (has[k])
          list.push_back(names[k]);
#endif
      return list;
    }

    /// The path of the BLAS library mapped into this process (Linux), or
    /// "" if none is.
    std::string
    loaded_blas()
    {
      std::ifstream maps("/proc/self/maps");
      std::string   line;
      while (std::getline(maps, line))
        {
          const std::size_t slash = line.find('/');
          if (slash == std::string::npos)
            continue;
          const std::string path = line.substr(slash);
          const std::string file = path.substr(path.rfind('/') + 1);
          if (file.find("blas") != std::string::npos &&
              file.find("cblas") == std::string::npos)
            return path;
        }
      return "";
    }
  } // namespace


  BuildInfo
  build_info()
  {
    BuildInfo info;
    info.version           = DEMFEM_VERSION;
    info.commit            = build_commit;
    info.modified          = build_modified;
    info.compiler          = DEMFEM_COMPILER;
    info.build_type        = DEMFEM_BUILD_TYPE;
    info.flags             = DEMFEM_FLAGS;
    info.deal_ii_flags     = DEMFEM_DEAL_II_FLAGS;
    info.deal_ii_version   = DEAL_II_PACKAGE_VERSION;
    info.trilinos_version  = TRILINOS_VERSION_STRING;
    info.glibc_version     = gnu_get_libc_version();
    info.target_level      = target_level();
    info.target_extensions = target_extensions();
    info.cpu_extensions    = cpu_extensions();
    info.kernels           = dem::to_string(dem::selected_kernel_set());
    info.blas              = loaded_blas();
    info.threads           = omp_get_max_threads();
    int initialized        = 0;
    MPI_Initialized(&initialized);
    if (initialized)
      MPI_Comm_size(MPI_COMM_WORLD, &info.mpi_ranks);
    return info;
  }


  void
  write_build_info(io::JsonWriter &json, const BuildInfo &info)
  {
    json.begin_object("build")
      .text("version", info.version)
      .text("commit", info.commit)
      .boolean("modified", info.modified)
      .text("compiler", info.compiler)
      .text("build_type", info.build_type)
      .text("flags", info.flags)
      .text("deal_ii_flags", info.deal_ii_flags)
      .text("deal_ii", info.deal_ii_version)
      .text("trilinos", info.trilinos_version)
      .text("glibc", info.glibc_version)
      .text("blas", info.blas)
      .text("target", info.target_level)
      .texts("target_extensions", info.target_extensions)
      .text("kernels", info.kernels)
      .texts("cpu_extensions", info.cpu_extensions)
      .integer("threads", info.threads)
      .integer("mpi_ranks", info.mpi_ranks)
      .end_object();
  }
} // namespace cases
