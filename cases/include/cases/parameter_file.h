#ifndef cases_parameter_file_h
#define cases_parameter_file_h

#include <dem/vec2.h>

#include <map>
#include <set>
#include <string>
#include <vector>

namespace dealii
{
  class ParameterHandler;
}

namespace cases
{
  /**
   * What a first pass over a .prm file finds before the entries are
   * declared: how many numbered subsections (`material 0`, `material 1`, …)
   * of each kind it holds. It also rejects what deal.II's parser would
   * accept silently: an entry set twice in the same subsection, numbered
   * subsections with a gap, binary garbage.
   */
  struct ParameterFileScan
  {
    /// The indices k of the `<kind> <k>` subsections per kind, at the top
    /// level.
    std::map<std::string, std::set<unsigned int>> numbered;
    std::string                                   path;

    /// One more than the largest index (0 if none).
    unsigned int
    count(const std::string &kind) const
    {
      const auto it = numbered.find(kind);
      return it == numbered.end() || it->second.empty() ?
               0 :
               *it->second.rbegin() + 1;
    }

    /**
     * Throws dem::Error if an index below count(kind) is missing, unless the
     * command has defaults for the first `with_defaults` of them.
     */
    void
    require_contiguous(const std::string &kind,
                       unsigned int       with_defaults = 0) const;
  };

  /// Scans the file; throws dem::Error naming the file and line.
  ParameterFileScan
  scan_parameter_file(const std::string &path);

  /**
   * Parses the file into `prm` (entries declared beforehand). An unknown
   * entry or subsection is reported with its file, line and subsection and
   * the closest declared names (by edit_distance()); values that do not match
   * their pattern and malformed lines become a dem::Error that names the file,
   * the line and what is allowed.
   */
  void
  parse_parameter_file(dealii::ParameterHandler &prm, const std::string &path);

  /// The Levenshtein distance of two names, ignoring case.
  std::size_t
  edit_distance(const std::string &a, const std::string &b);

  /// The (at most) n candidates closest to `name` by edit_distance(),
  /// closest first, ties in the candidates' order.
  std::vector<std::string>
  closest_names(const std::string              &name,
                const std::vector<std::string> &candidates,
                std::size_t                     n);

  /// The entries in the form users write them (every parameter as used).
  std::string
  parameters_as_text(const dealii::ParameterHandler &prm);

  /**
   * Every declared entry as a commented .prm listing: its documentation
   * (unit and meaning), the allowed values, and `set name = default`. This
   * is what `demfem <command> --print-parameters` prints and what the README
   * reference is generated from.
   */
  void
  print_documented_parameters(std::ostream                   &out,
                              const dealii::ParameterHandler &prm);

  /// The text is `auto` (any case, blanks around it).
  bool
  is_auto(const std::string &text);

  /// `auto` → 0, otherwise a number in [min, max]; errors name the entry.
  double
  parse_auto_or_number(const std::string &text,
                       const std::string &entry,
                       double             min,
                       double             max);

  /// "x, y" → a vector; errors name the entry.
  dem::Vec2
  parse_vector(const std::string &text, const std::string &entry);

  /// "x0,y0 ; x1,y1 ; …" → points; errors name the entry.
  std::vector<dem::Vec2>
  parse_points(const std::string &text, const std::string &entry);

  /// A comma-separated list of numbers, each in [min, max].
  std::vector<double>
  parse_number_list(const std::string &text,
                    const std::string &entry,
                    double             min,
                    double             max);

  /// The directory of a file path ("" → ".").
  std::string
  directory_of(const std::string &path);

  /// `path` as given if absolute, else relative to `directory`.
  std::string
  resolve_path(const std::string &path, const std::string &directory);
} // namespace cases

#endif
