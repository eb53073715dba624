#include <cases/analysis.h>
#include <dem/exceptions.h>

#include <io/atomic_file.h>
#include <io/fields.h>
#include <io/json_writer.h>

// GCC 12 with -march=native (AVX-512) reports false -Wmaybe-uninitialized
// warnings inside Eigen's vectorised kernels.
#if defined(__GNUC__) && !defined(__clang__)
#  pragma GCC diagnostic push
#  pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <Eigen/Dense>
#if defined(__GNUC__) && !defined(__clang__)
#  pragma GCC diagnostic pop
#endif

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <numeric>
#include <set>
#include <sstream>
#include <utility>

namespace cases
{
  namespace
  {
    constexpr double pi = 3.14159265358979323846;

    std::string
    to_string(double value)
    {
      std::ostringstream out;
      out.precision(17);
      out << value;
      return out.str();
    }

    /// Four significant digits, for messages.
    std::string
    brief(double value)
    {
      std::ostringstream out;
      out.precision(4);
      out << value;
      return out.str();
    }

    // Shoelace formula on n vertices starting at x, y, relative to vertex 0.
    double
    signed_area(const double *x, const double *y, std::size_t n)
    {
      if (n < 3)
        return 0.0;
      double twice_area = 0.0;
      for (std::size_t i = 1; i + 1 < n; ++i)
        twice_area +=
          (x[i] - x[0]) * (y[i + 1] - y[0]) - (x[i + 1] - x[0]) * (y[i] - y[0]);
      return 0.5 * twice_area;
    }

    // Single amplitude (max − min)/2 of n values (§2.6 item 6).
    double
    single_amplitude(const double *values, std::size_t n)
    {
      const auto [lo, hi] = std::minmax_element(values, values + n);
      return 0.5 * (*hi - *lo);
    }

    // Drift x_last − x_first of n values at times t, and the single
    // amplitude of x less the chord from (t_first, x_first) to
    // (t_last, x_last).
    void
    detrended_amplitude(const double *x,
                        const double *t,
                        std::size_t   n,
                        double       &amplitude,
                        double       &drift)
    {
      drift                 = x[n - 1] - x[0];
      const double duration = t[n - 1] - t[0];
      double       lo = 0.0, hi = 0.0;
      for (std::size_t i = 0; i < n; ++i)
        {
          const double y = x[i] - x[0] - drift * ((t[i] - t[0]) / duration);
          lo             = std::min(lo, y);
          hi             = std::max(hi, y);
        }
      amplitude = 0.5 * (hi - lo);
    }

    void
    check_finite(const std::vector<double> &values, const std::string &name)
    {
      for (std::size_t i = 0; i < values.size(); ++i)
        if (!std::isfinite(values[i]))
          throw dem::Error("cyclic series: " + name + "[" + std::to_string(i) +
                           "] is not finite");
    }

    double
    median_interval(const std::vector<double> &time)
    {
      std::vector<double> dt(time.size() - 1);
      for (std::size_t i = 0; i + 1 < time.size(); ++i)
        dt[i] = time[i + 1] - time[i];
      const auto middle = dt.begin() + dt.size() / 2;
      std::nth_element(dt.begin(), middle, dt.end());
      return *middle;
    }

    // Coefficient of determination R² = 1 − Σ(y − ŷ)²/Σ(y − ȳ)² of `fitted`
    // against `measured`; NaN when all measured values are equal.
    double
    r_squared(const std::vector<double> &measured,
              const std::vector<double> &fitted)
    {
      const double mean =
        std::accumulate(measured.begin(), measured.end(), 0.0) /
        measured.size();
      double residual = 0.0, total = 0.0;
      for (std::size_t i = 0; i < measured.size(); ++i)
        {
          residual += (measured[i] - fitted[i]) * (measured[i] - fitted[i]);
          total += (measured[i] - mean) * (measured[i] - mean);
        }
      return total > 0.0 ? 1.0 - residual / total :
                           std::numeric_limits<double>::quiet_NaN();
    }

    std::string
    trim(const std::string &s)
    {
      const auto begin = s.find_first_not_of(" \t");
      if (begin == std::string::npos)
        return "";
      const auto end = s.find_last_not_of(" \t");
      return s.substr(begin, end - begin + 1);
    }

    std::vector<std::string>
    split_fields(const std::string &line)
    {
      std::vector<std::string> fields;
      std::size_t              begin = 0;
      while (true)
        {
          const auto comma = line.find(',', begin);
          fields.push_back(trim(line.substr(begin, comma - begin)));
          if (comma == std::string::npos)
            return fields;
          begin = comma + 1;
        }
    }

    // Parses the whole field as a double (locale-independent); false if it
    // is not a number.
    bool
    parse_double(const std::string &field, double &value)
    {
      const char *first = field.data();
      const char *last  = field.data() + field.size();
      if (first != last && *first == '+')
        ++first;
      if (first == last)
        return false;
      const auto result = std::from_chars(first, last, value);
      return result.ec == std::errc() && result.ptr == last;
    }
  } // namespace



  double
  signed_shoelace_area(const std::vector<double> &x,
                       const std::vector<double> &y)
  {
    if (x.size() != y.size())
      throw dem::Error("shoelace area: " + std::to_string(x.size()) +
                       " x values but " + std::to_string(y.size()) +
                       " y values");
    return signed_area(x.data(), y.data(), x.size());
  }



  double
  shoelace_area(const std::vector<double> &x, const std::vector<double> &y)
  {
    return std::abs(signed_shoelace_area(x, y));
  }



  std::vector<LoopResult>
  compute_loops(const CyclicSeries &series, const LoopParameters &parameters)
  {
    const auto &t = series.time;
    const auto  n = t.size();
    if (series.axial_strain.size() != n || series.deviator_stress.size() != n ||
        series.lateral_strain.size() != n)
      throw dem::Error(
        "cyclic series: columns of different lengths (time " +
        std::to_string(n) + ", axial_strain " +
        std::to_string(series.axial_strain.size()) + ", deviator_stress " +
        std::to_string(series.deviator_stress.size()) + ", lateral_strain " +
        std::to_string(series.lateral_strain.size()) + ")");
    if (n < 2)
      throw dem::Error("cyclic series: " + std::to_string(n) +
                       " samples; a loop needs a whole cycle of them");
    if (!(parameters.period > 0.0) || !std::isfinite(parameters.period))
      throw dem::Error("loop analysis: the period must be positive and "
                       "finite, got " +
                       to_string(parameters.period));
    if (!std::isfinite(parameters.start_time))
      throw dem::Error("loop analysis: the start time is not finite");
    if (!(parameters.poisson_ratio > -1.0 && parameters.poisson_ratio <= 0.5))
      throw dem::Error("loop analysis: Poisson ratio " +
                       to_string(parameters.poisson_ratio) +
                       " outside (-1, 0.5]");
    check_finite(t, "time");
    check_finite(series.axial_strain, "axial_strain");
    check_finite(series.deviator_stress, "deviator_stress");
    check_finite(series.lateral_strain, "lateral_strain");
    for (const auto &[name, column] :
         {std::pair<const char *, const std::vector<double> *>{
            "volumetric_strain", &series.volumetric_strain},
          {"grain_deviator_stress", &series.grain_deviator_stress}})
      {
        if (!column->empty() && column->size() != n)
          throw dem::Error("cyclic series: " + std::string(name) + " has " +
                           std::to_string(column->size()) + " values, time " +
                           std::to_string(n) + " (it may also be empty)");
        check_finite(*column, name);
      }
    for (std::size_t i = 0; i + 1 < n; ++i)
      if (!(t[i + 1] > t[i]))
        throw dem::Error("cyclic series: time is not strictly increasing at "
                         "sample " +
                         std::to_string(i + 1) + " (t = " + to_string(t[i]) +
                         " then " + to_string(t[i + 1]) + ")");

    const double T  = parameters.period;
    const double t0 = parameters.start_time;
    // Samples on a cycle boundary (to round-off) belong to both loops; a
    // series may miss a cycle end by up to one sampling interval.
    const double round_off = 1e-9 * T;
    const double gap       = median_interval(t) + round_off;
    if (t.front() > t0 + gap)
      throw dem::Error("cyclic series starts at t = " + to_string(t.front()) +
                       ", after the start of cycle 1 (t0 = " + to_string(t0) +
                       ")");

    // γ = ε1 − ε3 on the 45° plane (§2.6 item 5).
    std::vector<double> shear_strain(n);
    for (std::size_t i = 0; i < n; ++i)
      shear_strain[i] = series.axial_strain[i] - series.lateral_strain[i];
    // ε_v, and the grains' deviator (§2.6 item 6); without them in the
    // series, 1 − (1 − ε1)(1 − ε3) and the loops' deviator.
    std::vector<double> volumetric = series.volumetric_strain;
    if (volumetric.empty())
      for (std::size_t i = 0; i < n; ++i)
        volumetric.push_back(1.0 - (1.0 - series.axial_strain[i]) *
                                     (1.0 - series.lateral_strain[i]));
    const std::vector<double> &grain_deviator =
      series.grain_deviator_stress.empty() ? series.deviator_stress :
                                             series.grain_deviator_stress;

    std::vector<LoopResult> loops;
    for (unsigned int k = 1;; ++k)
      {
        const double start = t0 + (k - 1) * T;
        const double end   = start + T;
        if (t.back() < end - gap)
          break;
        const std::size_t first =
          std::lower_bound(t.begin(), t.end(), start - round_off) - t.begin();
        const std::size_t last =
          std::upper_bound(t.begin(), t.end(), end + round_off) - t.begin();

        LoopResult loop;
        loop.cycle     = k;
        loop.n_samples = last - first;
        if (loop.n_samples < parameters.min_samples_per_cycle)
          throw dem::Error("cycle " + std::to_string(k) + " has " +
                           std::to_string(loop.n_samples) +
                           " samples, fewer than the " +
                           std::to_string(parameters.min_samples_per_cycle) +
                           " a loop needs: write the history more often");

        const double     *strain = series.axial_strain.data() + first;
        const double     *stress = series.deviator_stress.data() + first;
        const std::size_t m      = loop.n_samples;

        // §2.6 item 6: single amplitudes, E_sec, W_D, W_S, D.
        loop.strain_amplitude = single_amplitude(strain, m);
        loop.stress_amplitude = single_amplitude(stress, m);
        if (!(loop.strain_amplitude > 0.0) || !(loop.stress_amplitude > 0.0))
          throw dem::Error("cycle " + std::to_string(k) +
                           " has zero amplitude (strain amplitude " +
                           to_string(loop.strain_amplitude) +
                           ", stress amplitude " +
                           to_string(loop.stress_amplitude) + ")");
        loop.secant_modulus    = loop.stress_amplitude / loop.strain_amplitude;
        loop.dissipated_energy = std::abs(signed_area(strain, stress, m));
        loop.stored_energy =
          0.5 * loop.stress_amplitude * loop.strain_amplitude;
        loop.damping_ratio =
          loop.dissipated_energy / (4.0 * pi * loop.stored_energy);

        // §2.6 item 5: τ = σ_d/2, γ measured and assumed.
        loop.shear_strain_amplitude =
          single_amplitude(shear_strain.data() + first, m);
        if (!(loop.shear_strain_amplitude > 0.0))
          throw dem::Error("cycle " + std::to_string(k) +
                           " has zero shear strain amplitude (ε1 − ε3 is "
                           "constant)");
        loop.shear_stress_amplitude = 0.5 * loop.stress_amplitude;
        loop.shear_strain_amplitude_assumed =
          (1.0 + parameters.poisson_ratio) * loop.strain_amplitude;
        loop.shear_modulus =
          loop.shear_stress_amplitude / loop.shear_strain_amplitude;

        // Equivalent linear viscoelastic loop: W_D = π E'' ε_a².
        loop.loss_modulus =
          loop.dissipated_energy /
          (pi * loop.strain_amplitude * loop.strain_amplitude);
        loop.storage_modulus =
          std::sqrt(std::max(0.0,
                             loop.secant_modulus * loop.secant_modulus -
                               loop.loss_modulus * loop.loss_modulus));

        // Volumetric and lateral strain: drift end − start, amplitude of
        // the values less the chord between them.
        detrended_amplitude(volumetric.data() + first,
                            t.data() + first,
                            m,
                            loop.volumetric_strain_amplitude,
                            loop.volumetric_strain_drift);
        detrended_amplitude(series.lateral_strain.data() + first,
                            t.data() + first,
                            m,
                            loop.lateral_strain_amplitude,
                            loop.lateral_strain_drift);
        loop.grain_stress_amplitude =
          single_amplitude(grain_deviator.data() + first, m);
        loops.push_back(loop);
      }
    if (loops.empty())
      throw dem::Error("cyclic series from t = " + to_string(t.front()) +
                       " to " + to_string(t.back()) +
                       " holds no complete cycle of period " + to_string(T) +
                       " starting at t0 = " + to_string(t0));
    return loops;
  }



  BackbonePoint
  backbone_point(double                         amplitude,
                 const std::vector<LoopResult> &loops,
                 RepresentativeLoop             choice)
  {
    if (!(amplitude > 0.0) || !std::isfinite(amplitude))
      throw dem::Error("backbone point: the amplitude s0 must be positive, "
                       "got " +
                       to_string(amplitude));
    if (loops.empty())
      throw dem::Error("backbone point for s0 = " + to_string(amplitude) +
                       ": no loops");
    const std::size_t n = loops.size();
    const std::size_t used =
      choice == RepresentativeLoop::last_cycle ? 1 : (n + 1) / 2;

    BackbonePoint point;
    point.amplitude = amplitude;
    point.n_loops   = used;
    for (std::size_t i = n - used; i < n; ++i)
      {
        point.strain_amplitude += loops[i].strain_amplitude / used;
        point.stress_amplitude += loops[i].stress_amplitude / used;
        point.shear_strain_amplitude += loops[i].shear_strain_amplitude / used;
        point.shear_stress_amplitude += loops[i].shear_stress_amplitude / used;
        point.damping_ratio += loops[i].damping_ratio / used;
        point.shear_strain_amplitude_assumed +=
          loops[i].shear_strain_amplitude_assumed / used;
        point.volumetric_strain_amplitude +=
          loops[i].volumetric_strain_amplitude / used;
        point.volumetric_strain_drift +=
          loops[i].volumetric_strain_drift / used;
        point.lateral_strain_amplitude +=
          loops[i].lateral_strain_amplitude / used;
        point.lateral_strain_drift += loops[i].lateral_strain_drift / used;
        point.grain_stress_amplitude += loops[i].grain_stress_amplitude / used;
      }
    point.secant_modulus = point.stress_amplitude / point.strain_amplitude;
    point.shear_modulus =
      point.shear_stress_amplitude / point.shear_strain_amplitude;
    return point;
  }



  std::vector<unsigned int>
  representative_cycles(const std::vector<LoopResult> &loops,
                        RepresentativeLoop             choice)
  {
    const std::size_t         n    = loops.size();
    const std::size_t         used = choice == RepresentativeLoop::last_cycle ?
                                       std::min<std::size_t>(n, 1) :
                                       (n + 1) / 2;
    std::vector<unsigned int> cycles;
    for (std::size_t i = n - used; i < n; ++i)
      cycles.push_back(loops[i].cycle);
    return cycles;
  }



  double
  stress_amplitude_drift_per_cycle(const std::vector<LoopResult> &loops,
                                   RepresentativeLoop             choice)
  {
    const std::size_t n    = loops.size();
    const std::size_t used = representative_cycles(loops, choice).size();
    if (used < 2)
      return 0.0;
    // Least-squares slope Σ(k − k̄)(σ − σ̄)/Σ(k − k̄)².
    double k_mean = 0.0, s_mean = 0.0;
    for (std::size_t i = n - used; i < n; ++i)
      {
        k_mean += static_cast<double>(loops[i].cycle) / used;
        s_mean += loops[i].stress_amplitude / used;
      }
    double covariance = 0.0, variance = 0.0;
    for (std::size_t i = n - used; i < n; ++i)
      {
        const double dk = loops[i].cycle - k_mean;
        covariance += dk * (loops[i].stress_amplitude - s_mean);
        variance += dk * dk;
      }
    return covariance / variance;
  }



  HyperbolaFit
  fit_hyperbola(const std::vector<double> &x,
                const std::vector<double> &y,
                const std::string         &what)
  {
    const std::size_t n = x.size();
    if (y.size() != n)
      throw dem::Error(what + " fit: " + std::to_string(n) + " x values but " +
                       std::to_string(y.size()) + " y values");
    if (n < 2)
      throw dem::Error(what + " fit: " + std::to_string(n) +
                       " points; the hyperbola needs at least 2");
    for (std::size_t i = 0; i < n; ++i)
      if (!(x[i] > 0.0 && y[i] > 0.0) || !std::isfinite(x[i]) ||
          !std::isfinite(y[i]))
        throw dem::Error(what + " fit: point " + std::to_string(i) + " (" +
                         to_string(x[i]) + ", " + to_string(y[i]) +
                         ") is not positive and finite");

    // §2.6 item 7: x/y = a + b x by least squares; x is scaled to [0, 1]
    // and x/y to O(1) so that both columns carry the same weight.
    const double x_scale = *std::max_element(x.begin(), x.end());
    double       q_scale = 0.0;
    for (std::size_t i = 0; i < n; ++i)
      q_scale = std::max(q_scale, x[i] / y[i]);
    Eigen::MatrixXd matrix(n, 2);
    Eigen::VectorXd rhs(n);
    for (std::size_t i = 0; i < n; ++i)
      {
        matrix(i, 0) = 1.0;
        matrix(i, 1) = x[i] / x_scale;
        rhs(i)       = x[i] / y[i] / q_scale;
      }
    const auto qr = matrix.colPivHouseholderQr();
    if (qr.rank() < 2)
      throw dem::Error(what +
                       " fit: all points have the same x = " + to_string(x[0]) +
                       "; the hyperbola needs two distinct ones");
    const Eigen::Vector2d c = qr.solve(rhs);

    HyperbolaFit fit;
    fit.a        = c(0) * q_scale;
    fit.b        = c(1) * q_scale / x_scale;
    fit.n_points = n;
    if (!(fit.a > 0.0))
      throw dem::Error(what + " fit gives a = " + to_string(fit.a) +
                       " <= 0: no positive initial modulus 1/a (the points "
                       "do not lie on a softening hyperbola through 0)");
    if (!(fit.b > 0.0))
      throw dem::Error(what + " fit gives b = " + to_string(fit.b) +
                       " <= 0: no finite asymptote 1/b (the points show no "
                       "softening; extend the sweep to larger amplitudes)");
    std::vector<double> fitted(n);
    for (std::size_t i = 0; i < n; ++i)
      fitted[i] = fit.value(x[i]);
    fit.r_squared = r_squared(y, fitted);
    if (std::isnan(fit.r_squared))
      throw dem::Error(what + " fit: all y values are equal (" +
                       to_string(y[0]) + "), so there is no hyperbola");
    return fit;
  }



  HardinDrnevichModel
  fit_hardin_drnevich(const std::vector<BackbonePoint> &points)
  {
    const std::size_t n = points.size();
    if (n < 3)
      throw dem::Error("Hardin–Drnevich fit: " + std::to_string(n) +
                       " backbone points; it needs at least 3 (a sweep of "
                       "three or more amplitudes)");
    std::vector<double> strain(n), stress(n), gamma(n), tau(n), damping(n);
    for (std::size_t i = 0; i < n; ++i)
      {
        strain[i]  = points[i].strain_amplitude;
        stress[i]  = points[i].stress_amplitude;
        gamma[i]   = points[i].shear_strain_amplitude;
        tau[i]     = points[i].shear_stress_amplitude;
        damping[i] = points[i].damping_ratio;
        if (!std::isfinite(damping[i]))
          throw dem::Error("Hardin–Drnevich fit: the damping ratio of the "
                           "point with s0 = " +
                           to_string(points[i].amplitude) + " is not finite");
      }

    HardinDrnevichModel model;
    model.axial           = fit_hyperbola(strain, stress, "axial backbone");
    model.shear           = fit_hyperbola(gamma, tau, "shear backbone");
    model.initial_modulus = 1.0 / model.axial.a;
    model.ultimate_stress = 1.0 / model.axial.b;
    model.initial_shear_modulus  = 1.0 / model.shear.a;
    model.shear_strength         = 1.0 / model.shear.b;
    model.reference_shear_strain = model.shear.a / model.shear.b;

    // D_i ≈ D_max f_i with f_i = 1 − G/G_max at γ_i, least squares.
    Eigen::MatrixXd f(n, 1);
    Eigen::VectorXd d(n);
    for (std::size_t i = 0; i < n; ++i)
      {
        f(i, 0) = 1.0 - model.modulus_ratio(gamma[i]);
        d(i)    = damping[i];
      }
    model.max_damping_ratio = f.colPivHouseholderQr().solve(d)(0);
    std::vector<double> fitted(n);
    for (std::size_t i = 0; i < n; ++i)
      fitted[i] = model.damping_ratio(gamma[i]);
    // Equal damping ratios leave R² undefined: reported as 0 (1 if the
    // model still matches them, i.e. all are 0).
    model.damping_r_squared = r_squared(damping, fitted);
    if (std::isnan(model.damping_r_squared))
      model.damping_r_squared = fitted == damping ? 1.0 : 0.0;
    assess_fit(model, points);
    return model;
  }



  void
  assess_fit(HardinDrnevichModel              &model,
             const std::vector<BackbonePoint> &points)
  {
    // A fit is a description of the measured range (doc/design.md §2.9):
    // parameters far outside it are extrapolation, not measurement.
    double max_stress = 0, min_gamma = 0, max_gamma = 0;
    for (std::size_t i = 0; i < points.size(); ++i)
      {
        const double gamma = points[i].shear_strain_amplitude;
        max_stress         = std::max(max_stress, points[i].stress_amplitude);
        min_gamma          = i == 0 ? gamma : std::min(min_gamma, gamma);
        max_gamma          = std::max(max_gamma, gamma);
      }
    std::vector<std::string> reasons;
    const std::string        factor = brief(fit_range_factor);
    if (model.ultimate_stress > fit_range_factor * max_stress)
      reasons.push_back(
        "sigma_ult = " + brief(model.ultimate_stress) + " Pa is more than " +
        factor + " times the largest measured stress amplitude " +
        brief(max_stress) +
        " Pa (the backbone shows no softening within the sweep; extend it "
        "to larger amplitudes)");
    if (model.reference_shear_strain > fit_range_factor * max_gamma ||
        model.reference_shear_strain < min_gamma / fit_range_factor)
      reasons.push_back("gamma_r = " + brief(model.reference_shear_strain) +
                        " lies more than a factor " + factor +
                        " outside the measured shear strains " +
                        brief(min_gamma) + " .. " + brief(max_gamma));
    if (model.damping_r_squared < 0)
      reasons.push_back(
        "the damping R^2 = " + brief(model.damping_r_squared) +
        " is negative (D_max (1 - G/G_max) fits the damping ratios worse "
        "than their mean)");
    model.valid  = reasons.empty();
    model.reason = "";
    for (std::size_t k = 0; k < reasons.size(); ++k)
      model.reason += (k ? "; " : "") + reasons[k];
  }



  void
  write_loops_csv(const std::string &path, const std::vector<LoopResult> &loops)
  {
    io::AtomicFile file(path);
    io::write_csv_header<LoopResult>(file.stream());
    for (const LoopResult &loop : loops)
      io::write_csv_row(file.stream(), loop);
    file.commit();
  }



  void
  write_backbone_csv(const std::string                &path,
                     const std::vector<BackbonePoint> &points)
  {
    io::AtomicFile file(path);
    io::write_csv_header<BackbonePoint>(file.stream());
    for (const BackbonePoint &point : points)
      io::write_csv_row(file.stream(), point);
    file.commit();
  }



  void
  write_model_json(const std::string                           &path,
                   const HardinDrnevichModel                   &model,
                   const std::function<void(io::JsonWriter &)> &more)
  {
    const std::vector<std::pair<std::string, double>> values = {
      {"E_max", model.initial_modulus},
      {"sigma_ult", model.ultimate_stress},
      {"G_max", model.initial_shear_modulus},
      {"gamma_r", model.reference_shear_strain},
      {"D_max", model.max_damping_ratio},
      {"r_squared", model.axial.r_squared},
      {"a", model.axial.a},
      {"b", model.axial.b},
      {"a_shear", model.shear.a},
      {"b_shear", model.shear.b},
      {"tau_max", model.shear_strength},
      {"r_squared_shear", model.shear.r_squared},
      {"r_squared_damping", model.damping_r_squared}};
    for (const auto &[key, value] : values)
      if (!std::isfinite(value))
        throw dem::Error("model for '" + path + "': " + key +
                         " is not finite (JSON cannot hold it)");

    io::AtomicFile file(path);
    io::JsonWriter json(file.stream());
    json.text("model", "hardin-drnevich");
    for (const auto &[key, value] : values)
      json.number(key, value);
    json.boolean("valid", model.valid).text("reason", model.reason);
    json.integer("n_points", model.axial.n_points)
      .text("r_squared_definition",
            "coefficient of determination of the fitted hyperbola against "
            "the measured amplitudes, in stress space");
    json.inline_object("units");
    for (const auto &[key, unit] :
         std::vector<std::pair<const char *, const char *>>{{"E_max", "Pa"},
                                                            {"sigma_ult", "Pa"},
                                                            {"G_max", "Pa"},
                                                            {"tau_max", "Pa"},
                                                            {"gamma_r", "1"},
                                                            {"D_max", "1"},
                                                            {"a", "1/Pa"},
                                                            {"b", "1/Pa"},
                                                            {"a_shear", "1/Pa"},
                                                            {"b_shear",
                                                             "1/Pa"}})
      json.text(key, unit);
    json.end_object();
    if (more)
      more(json);
    json.end();
    file.commit();
  }



  bool
  CsvTable::has_column(const std::string &name) const
  {
    return numeric.count(name) != 0 || text.count(name) != 0;
  }



  const std::vector<double> &
  CsvTable::column(const std::string &name) const
  {
    const auto it = numeric.find(name);
    if (it != numeric.end())
      return it->second;
    std::string list;
    for (const auto &c : column_names)
      list += (list.empty() ? "" : ", ") + c;
    throw dem::Error("'" + path + "': no numeric column '" + name +
                     "' (columns: " + list + ")");
  }



  const std::vector<std::string> &
  CsvTable::text_column(const std::string &name) const
  {
    const auto it = text.find(name);
    if (it == text.end())
      throw dem::Error("'" + path + "': no text column '" + name + "'");
    return it->second;
  }



  CsvTable
  read_csv_table(const std::string              &path,
                 const std::vector<std::string> &text_columns)
  {
    std::ifstream in(path);
    if (!in)
      throw dem::Error("cannot open '" + path + "' for reading");

    CsvTable table;
    table.path = path;
    std::string line;
    if (!std::getline(in, line))
      throw dem::Error("'" + path + "' is empty (no header line)");
    if (!line.empty() && line.back() == '\r')
      line.pop_back();
    table.column_names = split_fields(line);

    const std::set<std::string> text_names(text_columns.begin(),
                                           text_columns.end());
    std::set<std::string>       seen;
    std::vector<bool>           is_text;
    for (const auto &name : table.column_names)
      {
        if (name.empty())
          throw dem::Error("'" + path + "':1: empty column name in the header");
        if (!seen.insert(name).second)
          throw dem::Error("'" + path + "':1: column '" + name +
                           "' appears twice");
        is_text.push_back(text_names.count(name) != 0);
      }

    std::vector<std::vector<double> *>      numeric_columns;
    std::vector<std::vector<std::string> *> text_columns_by_index;
    for (std::size_t j = 0; j < table.column_names.size(); ++j)
      {
        const auto &name = table.column_names[j];
        numeric_columns.push_back(is_text[j] ? nullptr : &table.numeric[name]);
        text_columns_by_index.push_back(is_text[j] ? &table.text[name] :
                                                     nullptr);
      }

    const std::size_t n_columns = table.column_names.size();
    for (std::size_t line_number = 2; std::getline(in, line); ++line_number)
      {
        if (!line.empty() && line.back() == '\r')
          line.pop_back();
        if (trim(line).empty())
          continue;
        const auto fields = split_fields(line);
        if (fields.size() != n_columns)
          throw dem::Error("'" + path + "':" + std::to_string(line_number) +
                           ": " + std::to_string(fields.size()) +
                           " fields, but the header has " +
                           std::to_string(n_columns));
        for (std::size_t j = 0; j < n_columns; ++j)
          if (is_text[j])
            text_columns_by_index[j]->push_back(fields[j]);
          else
            {
              double value;
              if (!parse_double(fields[j], value))
                throw dem::Error("'" + path +
                                 "':" + std::to_string(line_number) +
                                 ": column '" + table.column_names[j] + "': '" +
                                 fields[j] + "' is not a number");
              numeric_columns[j]->push_back(value);
            }
        ++table.rows;
      }
    if (in.bad())
      throw dem::Error("reading '" + path + "' failed (I/O error)");
    return table;
  }



  std::string
  axial_stress_column(const std::string &axial_stress)
  {
    if (axial_stress == "load_cell")
      return "axial_stress";
    if (axial_stress == "grains")
      return "bottom_grain_stress";
    if (axial_stress == "weight_corrected")
      return "weight_corrected_bottom_stress";
    throw dem::Error("axial stress '" + axial_stress +
                     "' is none of load_cell, grains, weight_corrected");
  }



  CyclicSeries
  cyclic_series(const CsvTable &history, const std::string &axial_stress)
  {
    const std::string column = axial_stress_column(axial_stress);
    const bool        grains = axial_stress != "load_cell";
    const auto       &phase  = history.text_column("phase");
    const auto       &time   = history.column("time");
    const auto       &strain = history.column("axial_strain");
    // The load cell's deviator, or the grains' on the bottom platen (less
    // their weight with weight_corrected).
    const auto &stress = history.column(grains ? column : "deviator_stress");
    const std::vector<double> *confining =
      grains ? &history.column("confining_stress") : nullptr;
    const auto &lateral = history.column("lateral_strain");
    // ε_v and the grains' deviator, when the table has them (older
    // histories may not).
    const std::vector<double> *volumetric =
      history.has_column("volumetric_strain") ?
        &history.column("volumetric_strain") :
        nullptr;
    const bool has_grains = history.has_column("bottom_grain_stress") &&
                            history.has_column("confining_stress");
    const std::vector<double> *bottom =
      has_grains ? &history.column("bottom_grain_stress") : nullptr;
    const std::vector<double> *lateral_confining =
      has_grains ? &history.column("confining_stress") : nullptr;

    CyclicSeries series;
    for (std::size_t i = 0; i < history.n_rows(); ++i)
      if (phase[i] == "cyclic")
        {
          series.time.push_back(time[i]);
          series.axial_strain.push_back(strain[i]);
          series.deviator_stress.push_back(
            confining ? stress[i] - (*confining)[i] : stress[i]);
          series.lateral_strain.push_back(lateral[i]);
          if (volumetric)
            series.volumetric_strain.push_back((*volumetric)[i]);
          if (bottom)
            series.grain_deviator_stress.push_back((*bottom)[i] -
                                                   (*lateral_confining)[i]);
        }
    if (series.time.empty())
      throw dem::Error("'" + history.source() +
                       "' has no row in phase "
                       "'cyclic'");
    return series;
  }
} // namespace cases
