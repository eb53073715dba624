// Statistics over specimens (doc/design.md §2.10, §2.11). Only +, −, ×, ÷,
// sqrt and dem::portable::atan: the same bits on every machine.

#include <cases/ensemble_statistics.h>
#include <dem/exceptions.h>
#include <dem/portable_math.h>

#include <io/atomic_file.h>
#include <io/fields.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>

namespace cases
{
  namespace
  {
    constexpr double pi  = 3.14159265358979323846;
    constexpr double nan = std::numeric_limits<double>::quiet_NaN();

    /// A(t|ν) = P(|T| < t) for t ≥ 0 (Abramowitz and Stegun 26.7.3–4).
    double
    central_probability(const double t, const unsigned int nu)
    {
      const double n  = nu;
      const double c2 = n / (n + t * t); // cos²θ, tanθ = t/√ν
      const double s  = t / std::sqrt(n + t * t);
      if (nu % 2 == 0)
        {
          double term = 1, sum = 1;
          for (unsigned int j = 1; 2 * j <= nu - 2; ++j)
            {
              term = term * c2 * (2.0 * j - 1.0) / (2.0 * j);
              sum += term;
            }
          return s * sum;
        }
      const double theta = dem::portable::atan(t / std::sqrt(n));
      if (nu == 1)
        return 2 * theta / pi;
      double term = 1, sum = 1;
      for (unsigned int j = 1; 2 * j + 3 <= nu; ++j)
        {
          term = term * c2 * (2.0 * j) / (2.0 * j + 1.0);
          sum += term;
        }
      return 2 * (theta + s * std::sqrt(c2) * sum) / pi;
    }
  } // namespace


  double
  student_t_cdf(const double t, const unsigned int degrees_of_freedom)
  {
    if (degrees_of_freedom == 0)
      throw dem::Error("student_t_cdf: needs at least one degree of freedom");
    if (std::isnan(t))
      return nan;
    if (std::isinf(t))
      return t > 0 ? 1.0 : 0.0;
    const double a = central_probability(t < 0 ? -t : t, degrees_of_freedom);
    return t < 0 ? 0.5 - 0.5 * a : 0.5 + 0.5 * a;
  }


  double
  student_t_quantile(const double p, const unsigned int degrees_of_freedom)
  {
    if (degrees_of_freedom == 0)
      throw dem::Error(
        "student_t_quantile: needs at least one degree of freedom");
    if (!(p > 0 && p < 1))
      throw dem::Error("student_t_quantile: p must be in (0, 1)");
    if (p < 0.5)
      return -student_t_quantile(1 - p, degrees_of_freedom);
    if (p == 0.5)
      return 0;
    double low = 0, high = 1;
    while (student_t_cdf(high, degrees_of_freedom) < p)
      {
        low = high;
        high *= 2;
        if (high > 1e300)
          return std::numeric_limits<double>::infinity();
      }
    // Bisection until the interval holds no double between its ends.
    for (int i = 0; i < 2000; ++i)
      {
        const double middle = low + 0.5 * (high - low);
        if (middle <= low || middle >= high)
          break;
        if (student_t_cdf(middle, degrees_of_freedom) < p)
          low = middle;
        else
          high = middle;
      }
    return low + 0.5 * (high - low);
  }


  Summary
  summarize(const std::vector<double> &values, const double level)
  {
    Summary s;
    s.n = static_cast<unsigned int>(values.size());
    if (s.n == 0)
      {
        s.mean = s.sd = s.se = s.ci_low = s.ci_high = nan;
        return s;
      }
    double sum = 0;
    for (const double v : values)
      sum += v;
    s.mean = sum / s.n;
    if (s.n < 2)
      {
        s.sd = s.se = s.ci_low = s.ci_high = nan;
        return s;
      }
    double squares = 0;
    for (const double v : values)
      squares += (v - s.mean) * (v - s.mean);
    s.sd           = std::sqrt(squares / (s.n - 1));
    s.se           = s.sd / std::sqrt(static_cast<double>(s.n));
    const double t = student_t_quantile(0.5 + 0.5 * level, s.n - 1);
    s.ci_low       = s.mean - t * s.se;
    s.ci_high      = s.mean + t * s.se;
    return s;
  }


  bool
  excludes_zero(const Summary &summary)
  {
    return summary.n >= 2 && (summary.ci_low > 0 || summary.ci_high < 0);
  }


  unsigned int
  specimens_for_half_width(const Summary &summary,
                           const double   half_width,
                           const double   level)
  {
    if (summary.n < 2 || !std::isfinite(summary.sd) || !(half_width > 0))
      return 0;
    constexpr unsigned int cap = 1000000;
    const double           p   = 0.5 + 0.5 * level;
    // With t ≥ z the normal quantile's n is a lower bound (z of the 95 %
    // interval; other levels start from n = 2).
    const double z     = level == 0.95 ? 1.959963984540054 : 0.0;
    const double ratio = z * summary.sd / half_width;
    if (ratio * ratio >= cap)
      return cap;
    unsigned int n = std::max(2u, static_cast<unsigned int>(ratio * ratio));
    while (n < cap && student_t_quantile(p, n - 1) * summary.sd /
                          std::sqrt(static_cast<double>(n)) >
                        half_width)
      ++n;
    return n;
  }


  std::vector<double>
  paired_relative_differences(const std::vector<double> &a,
                              const std::vector<double> &b)
  {
    if (a.size() != b.size())
      throw dem::Error("paired differences: " + std::to_string(a.size()) +
                       " and " + std::to_string(b.size()) +
                       " values are not pairs");
    std::vector<double> d;
    for (std::size_t k = 0; k < a.size(); ++k)
      if (a[k] != 0)
        d.push_back((b[k] - a[k]) / std::abs(a[k]));
    return d;
  }


  PairedDifference
  paired_difference(const std::vector<double> &a,
                    const std::vector<double> &b,
                    const double               level)
  {
    PairedDifference result;
    result.relative = summarize(paired_relative_differences(a, b), level);
    result.resolved = excludes_zero(result.relative);
    return result;
  }


  std::uint64_t
  SplitMix64::next()
  {
    std::uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
    z               = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z               = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }


  std::size_t
  SplitMix64::below(const std::size_t n)
  {
    return static_cast<std::size_t>(next() % n);
  }


  double
  sorted_quantile(const std::vector<double> &sorted, const double p)
  {
    if (sorted.empty())
      return nan;
    const double      h = (sorted.size() - 1) * p;
    const std::size_t j = static_cast<std::size_t>(h);
    if (j + 1 >= sorted.size())
      return sorted.back();
    return sorted[j] + (h - j) * (sorted[j + 1] - sorted[j]);
  }


  std::vector<BootstrapInterval>
  bootstrap_percentile_intervals(
    const std::size_t                     n,
    const std::size_t                     m,
    const unsigned int                    n_resamples,
    const std::uint64_t                   seed,
    const std::function<std::optional<std::vector<double>>(
      const std::vector<std::size_t> &)> &statistic,
    const double                          level)
  {
    if (n == 0)
      throw dem::Error("bootstrap: no samples to draw from");
    SplitMix64                       generator(seed);
    std::vector<std::vector<double>> estimates(m);
    std::vector<std::size_t>         chosen(n);
    for (unsigned int r = 0; r < n_resamples; ++r)
      {
        for (std::size_t &c : chosen)
          c = generator.below(n);
        const std::optional<std::vector<double>> value = statistic(chosen);
        if (!value)
          continue;
        if (value->size() != m)
          throw dem::Error("bootstrap: the statistic gave " +
                           std::to_string(value->size()) + " estimates, not " +
                           std::to_string(m));
        for (std::size_t j = 0; j < m; ++j)
          estimates[j].push_back((*value)[j]);
      }
    std::vector<BootstrapInterval> intervals(m);
    for (std::size_t j = 0; j < m; ++j)
      {
        std::sort(estimates[j].begin(), estimates[j].end());
        intervals[j].low  = sorted_quantile(estimates[j], 0.5 - 0.5 * level);
        intervals[j].high = sorted_quantile(estimates[j], 0.5 + 0.5 * level);
        intervals[j].n_estimates =
          static_cast<unsigned int>(estimates[j].size());
      }
    return intervals;
  }


  const std::array<const char *, EnsembleBackbonePoint::n_quantities>
    EnsembleBackbonePoint::quantities = {{"strain_amplitude",
                                          "stress_amplitude",
                                          "shear_strain_amplitude",
                                          "shear_stress_amplitude",
                                          "secant_modulus",
                                          "damping_ratio",
                                          "shear_strain_amplitude_assumed",
                                          "shear_modulus",
                                          "volumetric_strain_amplitude",
                                          "volumetric_strain_drift",
                                          "lateral_strain_amplitude",
                                          "lateral_strain_drift",
                                          "grain_stress_amplitude"}};

  const std::array<const char *, EnsembleBackbonePoint::n_quantities>
    EnsembleBackbonePoint::units = {
      {"1", "Pa", "1", "Pa", "Pa", "1", "1", "Pa", "1", "1", "1", "1", "Pa"}};


  const std::vector<std::string> &
  EnsembleBackbonePoint::column_names()
  {
    static const std::vector<std::string> names = [] {
      std::vector<std::string> n;
      for (const char *q : quantities)
        for (const char *s : {"mean", "sd", "se", "ci_low", "ci_high"})
          n.push_back(std::string(q) + "_" + s);
      return n;
    }();
    return names;
  }


  double
  backbone_quantity(const BackbonePoint &p, const std::size_t q)
  {
    switch (q)
      {
        case 0:
          return p.strain_amplitude;
        case 1:
          return p.stress_amplitude;
        case 2:
          return p.shear_strain_amplitude;
        case 3:
          return p.shear_stress_amplitude;
        case 4:
          return p.secant_modulus;
        case 5:
          return p.damping_ratio;
        case 6:
          return p.shear_strain_amplitude_assumed;
        case 7:
          return p.shear_modulus;
        case 8:
          return p.volumetric_strain_amplitude;
        case 9:
          return p.volumetric_strain_drift;
        case 10:
          return p.lateral_strain_amplitude;
        case 11:
          return p.lateral_strain_drift;
        case 12:
          return p.grain_stress_amplitude;
      }
    throw dem::Error("backbone_quantity: no quantity " + std::to_string(q));
  }


  std::vector<BackbonePoint>
  mean_backbone(const std::vector<std::vector<BackbonePoint>> &specimens,
                const std::vector<std::size_t>                &chosen)
  {
    if (specimens.empty() || chosen.empty())
      throw dem::Error("mean backbone: no specimens");
    const std::size_t          n_amplitudes = specimens[0].size();
    std::vector<BackbonePoint> mean(n_amplitudes);
    for (std::size_t k = 0; k < n_amplitudes; ++k)
      {
        BackbonePoint &m = mean[k];
        m.amplitude      = specimens[0][k].amplitude;
        m.n_loops        = specimens[0][k].n_loops;
        for (const std::size_t s : chosen)
          {
            if (specimens[s].size() != n_amplitudes)
              throw dem::Error("mean backbone: the specimens have different "
                               "amplitudes");
            const BackbonePoint &p = specimens[s][k];
            m.strain_amplitude += p.strain_amplitude;
            m.stress_amplitude += p.stress_amplitude;
            m.shear_strain_amplitude += p.shear_strain_amplitude;
            m.shear_stress_amplitude += p.shear_stress_amplitude;
            m.secant_modulus += p.secant_modulus;
            m.damping_ratio += p.damping_ratio;
            m.shear_strain_amplitude_assumed +=
              p.shear_strain_amplitude_assumed;
            m.shear_modulus += p.shear_modulus;
            m.volumetric_strain_amplitude += p.volumetric_strain_amplitude;
            m.volumetric_strain_drift += p.volumetric_strain_drift;
            m.lateral_strain_amplitude += p.lateral_strain_amplitude;
            m.lateral_strain_drift += p.lateral_strain_drift;
            m.grain_stress_amplitude += p.grain_stress_amplitude;
          }
        const double n = static_cast<double>(chosen.size());
        m.strain_amplitude /= n;
        m.stress_amplitude /= n;
        m.shear_strain_amplitude /= n;
        m.shear_stress_amplitude /= n;
        m.secant_modulus /= n;
        m.damping_ratio /= n;
        m.shear_strain_amplitude_assumed /= n;
        m.shear_modulus /= n;
        m.volumetric_strain_amplitude /= n;
        m.volumetric_strain_drift /= n;
        m.lateral_strain_amplitude /= n;
        m.lateral_strain_drift /= n;
        m.grain_stress_amplitude /= n;
      }
    return mean;
  }


  EnsembleBackbone
  ensemble_backbone(const std::vector<std::vector<BackbonePoint>> &specimens)
  {
    std::vector<std::size_t> all(specimens.size());
    for (std::size_t s = 0; s < all.size(); ++s)
      all[s] = s;
    EnsembleBackbone e;
    e.mean = mean_backbone(specimens, all);
    for (std::size_t k = 0; k < e.mean.size(); ++k)
      {
        EnsembleBackbonePoint row;
        row.amplitude   = e.mean[k].amplitude;
        row.n_specimens = static_cast<unsigned int>(specimens.size());
        for (std::size_t q = 0; q < EnsembleBackbonePoint::n_quantities; ++q)
          {
            std::vector<double> values;
            for (const std::vector<BackbonePoint> &specimen : specimens)
              values.push_back(backbone_quantity(specimen[k], q));
            const Summary s = summarize(values);
            row.values[q]   = {{backbone_quantity(e.mean[k], q),
                                s.sd,
                                s.se,
                                s.ci_low,
                                s.ci_high}};
          }
        e.summary.push_back(row);
      }
    return e;
  }


  void
  write_backbone_ensemble_csv(const std::string                        &path,
                              const std::vector<EnsembleBackbonePoint> &rows)
  {
    io::AtomicFile file(path);
    file.stream() << std::setprecision(17);
    io::write_csv_header<EnsembleBackbonePoint>(file.stream());
    for (const EnsembleBackbonePoint &row : rows)
      io::write_csv_row(file.stream(), row);
    file.commit();
  }


  ModelIntervals
  bootstrap_model_intervals(
    const std::vector<std::vector<BackbonePoint>> &specimens,
    const unsigned int                             n_resamples,
    const std::uint64_t                            seed)
  {
    const std::vector<std::string>       names = {"initial_modulus",
                                                  "ultimate_stress",
                                                  "initial_shear_modulus",
                                                  "reference_shear_strain",
                                                  "max_damping_ratio"};
    const std::vector<BootstrapInterval> intervals =
      bootstrap_percentile_intervals(
        specimens.size(),
        names.size(),
        n_resamples,
        seed,
        [&](const std::vector<std::size_t> &chosen)
          -> std::optional<std::vector<double>> {
          try
            {
              const HardinDrnevichModel m =
                fit_hardin_drnevich(mean_backbone(specimens, chosen));
              return std::vector<double>{m.initial_modulus,
                                         m.ultimate_stress,
                                         m.initial_shear_modulus,
                                         m.reference_shear_strain,
                                         m.max_damping_ratio};
            }
          catch (const dem::Error &)
            {
              return std::nullopt;
            }
        });
    ModelIntervals result;
    result.n_specimens = static_cast<unsigned int>(specimens.size());
    result.n_resamples = n_resamples;
    result.seed        = seed;
    for (std::size_t j = 0; j < names.size(); ++j)
      result.parameters.emplace_back(names[j], intervals[j]);
    return result;
  }
} // namespace cases
