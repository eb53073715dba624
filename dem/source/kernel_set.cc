// The choice of the particle-pair kernels' instruction set (dem/kernel_set.h).
#include <dem/exceptions.h>
#include <dem/kernel_set.h>

#include <atomic>
#include <cstdlib>

namespace dem
{
  namespace
  {
    // -1: not chosen yet (the environment decides on first use).
    std::atomic<int> chosen{-1};

    std::string
    allowed()
    {
      std::string names;
      for (const KernelSet set : available_kernel_sets())
        names += (names.empty() ? "" : ", ") + to_string(set);
      return names;
    }


    KernelSet
    from_environment()
    {
      const char *value = std::getenv("DEMFEM_KERNELS");
      if (value == nullptr || *value == '\0')
        {
          const std::vector<KernelSet> sets = available_kernel_sets();
          return sets.back();
        }
      const std::string name = value;
      for (const KernelSet set : {KernelSet::baseline, KernelSet::avx2})
        if (name == to_string(set))
          {
            if (!kernel_set_available(set))
              throw Error("DEMFEM_KERNELS = " + name +
                          ": this build or CPU has no such kernels (the " +
                          "AVX2 kernels come with a build for the generic " +
                          "x86-64, -DDEMFEM_NATIVE=OFF, on a CPU with " +
                          "AVX2); allowed here: " + allowed() + ", or unset");
            return set;
          }
      throw Error("DEMFEM_KERNELS = " + name +
                  " is unknown; allowed: baseline, avx2, or unset (the " +
                  "fastest the build and CPU have)");
    }
  } // namespace


  std::string
  to_string(const KernelSet set)
  {
    return set == KernelSet::avx2 ? "avx2" : "baseline";
  }


  bool
  kernel_set_available(const KernelSet set)
  {
    if (set == KernelSet::baseline)
      return true;
#if defined(DEM_AVX2_KERNELS)
    // libgcc checks the CPU's and the operating system's support (XSAVE of
    // the 256-bit registers).
    return __builtin_cpu_supports("avx2");
#else
    return false;
#endif
  }


  std::vector<KernelSet>
  available_kernel_sets()
  {
    std::vector<KernelSet> sets{KernelSet::baseline};
    if (kernel_set_available(KernelSet::avx2))
      sets.push_back(KernelSet::avx2);
    return sets;
  }


  KernelSet
  selected_kernel_set()
  {
    int set = chosen.load();
    if (set < 0)
      {
        set = static_cast<int>(from_environment());
        chosen.store(set);
      }
    return static_cast<KernelSet>(set);
  }


  void
  select_kernel_set(const KernelSet set)
  {
    if (!kernel_set_available(set))
      throw Error("kernel set " + to_string(set) +
                  " is not available in this build or on this CPU");
    chosen.store(static_cast<int>(set));
  }
} // namespace dem
