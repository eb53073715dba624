#include <deal.II/base/exceptions.h>
#include <deal.II/base/parameter_handler.h>

#include <cases/parameter_file.h>
#include <dem/exceptions.h>

#include <boost/property_tree/json_parser.hpp>
#include <boost/property_tree/ptree.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>

namespace cases
{
  namespace
  {
    std::string
    trim(const std::string &s)
    {
      const auto begin = s.find_first_not_of(" \t\r");
      if (begin == std::string::npos)
        return "";
      const auto end = s.find_last_not_of(" \t\r");
      return s.substr(begin, end - begin + 1);
    }

    std::string
    lower(std::string s)
    {
      for (char &c : s)
        c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
      return s;
    }

    /// Strict parse of one floating-point number (no trailing text).
    bool
    parse_double(const std::string &text, double &value)
    {
      const std::string t = trim(text);
      if (t.empty())
        return false;
      char *end = nullptr;
      value     = std::strtod(t.c_str(), &end);
      return end == t.c_str() + t.size();
    }

    std::vector<std::string>
    split(const std::string &s, const char separator)
    {
      std::vector<std::string> parts;
      std::string              part;
      std::istringstream       in(s);
      while (std::getline(in, part, separator))
        parts.push_back(trim(part));
      if (!s.empty() && s.back() == separator)
        parts.emplace_back();
      return parts;
    }
  } // namespace


  ParameterFileScan
  scan_parameter_file(const std::string &path)
  {
    std::ifstream in(path, std::ios::binary);
    if (!in)
      throw dem::Error("parameter file '" + path + "' cannot be opened");
    ParameterFileScan                             scan;
    std::map<std::string, std::set<unsigned int>> indices;
    std::vector<std::string>                      stack;
    std::map<std::string, unsigned>               seen; // path/entry → line
    std::string                                   line;
    unsigned                                      number = 0;
    while (std::getline(in, line))
      {
        ++number;
        const std::string where = path + ":" + std::to_string(number);
        for (const char c : line)
          if ((static_cast<unsigned char>(c) < 32 && c != '\t' && c != '\r') ||
              c == 127)
            throw dem::Error(where + ": the line holds a control character "
                                     "(binary data in a parameter file?)");
        std::string content = line.substr(0, line.find('#'));
        content             = trim(content);
        if (content.empty())
          continue;
        // A trailing backslash continues the line (deal.II syntax).
        while (!content.empty() && content.back() == '\\' &&
               std::getline(in, line))
          {
            ++number;
            content.pop_back();
            content += " " + trim(line.substr(0, line.find('#')));
          }
        std::istringstream words(content);
        std::string        keyword;
        words >> keyword;
        const std::string key = lower(keyword);
        if (key == "subsection")
          {
            std::string name;
            std::getline(words, name);
            name = trim(name);
            if (stack.empty())
              {
                const auto space = name.find_last_of(' ');
                if (space != std::string::npos)
                  {
                    const std::string kind  = trim(name.substr(0, space));
                    const std::string index = name.substr(space + 1);
                    if (!index.empty() &&
                        index.find_first_not_of("0123456789") ==
                          std::string::npos &&
                        index.size() < 7)
                      indices[kind].insert(
                        static_cast<unsigned>(std::stoul(index)));
                  }
              }
            stack.push_back(name);
          }
        else if (key == "end")
          {
            if (stack.empty())
              throw dem::Error(where + ": 'end' without an open subsection");
            stack.pop_back();
          }
        else if (key == "set")
          {
            std::string rest;
            std::getline(words, rest);
            const auto equal = rest.find('=');
            if (equal == std::string::npos)
              throw dem::Error(where + ": 'set' needs the form 'set name = "
                                       "value'");
            std::string entry;
            for (const std::string &s : stack)
              entry += s + "/";
            entry += trim(rest.substr(0, equal));
            const auto previous = seen.find(entry);
            if (previous != seen.end())
              throw dem::Error(where + ": entry '" + entry +
                               "' is set twice (first on line " +
                               std::to_string(previous->second) + ")");
            seen[entry] = number;
          }
        else if (key == "include")
          throw dem::Error(where + ": 'include' is not supported; put every "
                                   "entry in one file");
      }
    if (!stack.empty())
      throw dem::Error(path + ": subsection '" + stack.back() +
                       "' is not closed with 'end'");
    scan.numbered = indices;
    scan.path     = path;
    return scan;
  }


  void
  ParameterFileScan::require_contiguous(const std::string &kind,
                                        const unsigned int with_defaults) const
  {
    const auto it = numbered.find(kind);
    if (it == numbered.end())
      return;
    for (unsigned int k = with_defaults; k < count(kind); ++k)
      if (it->second.count(k) == 0)
        throw dem::Error(path + ": subsection '" + kind + " " +
                         std::to_string(count(kind) - 1) + "' is given but '" +
                         kind + " " + std::to_string(k) +
                         "' is missing (number them from 0 without gaps)");
  }


  std::size_t
  edit_distance(const std::string &a, const std::string &b)
  {
    // Levenshtein distance, case-insensitive, one row at a time.
    const std::string        x = lower(a), y = lower(b);
    std::vector<std::size_t> row(y.size() + 1);
    for (std::size_t j = 0; j <= y.size(); ++j)
      row[j] = j;
    for (std::size_t i = 1; i <= x.size(); ++i)
      {
        std::size_t diagonal = row[0];
        row[0]               = i;
        for (std::size_t j = 1; j <= y.size(); ++j)
          {
            const std::size_t above = row[j];
            row[j]                  = std::min({row[j] + 1,
                                                row[j - 1] + 1,
                                                diagonal + (x[i - 1] == y[j - 1] ? 0 : 1)});
            diagonal                = above;
          }
      }
    return row[y.size()];
  }


  std::vector<std::string>
  closest_names(const std::string              &name,
                const std::vector<std::string> &candidates,
                const std::size_t               n)
  {
    std::vector<std::pair<std::size_t, std::string>> ranked;
    for (const std::string &c : candidates)
      ranked.emplace_back(edit_distance(name, c), c);
    std::stable_sort(ranked.begin(),
                     ranked.end(),
                     [](const auto &l, const auto &r) {
                       return l.first < r.first;
                     });
    std::vector<std::string> names;
    for (std::size_t k = 0; k < ranked.size() && k < n; ++k)
      names.push_back(ranked[k].second);
    return names;
  }


  namespace
  {
    /// "'a', 'b' or 'c'".
    std::string
    quoted_list(const std::vector<std::string> &names)
    {
      std::string out;
      for (std::size_t k = 0; k < names.size(); ++k)
        out += (k == 0                ? "" :
                k + 1 == names.size() ? " or " :
                                        ", ") +
               ("'" + names[k] + "'");
      return out;
    }

    /**
     * Checks every `set` and `subsection` line of the file against the
     * declared entries and throws dem::Error for the first unknown one,
     * naming the file, the line, the subsection and the closest declared
     * names. deal.II's own message for it names neither the subsection's
     * entries nor what was probably meant.
     */
    void
    check_declared_names(const dealii::ParameterHandler &prm,
                         const std::string              &path)
    {
      std::stringstream json;
      prm.print_parameters(json, dealii::ParameterHandler::JSON);
      boost::property_tree::ptree declared;
      boost::property_tree::read_json(json, declared);

      std::ifstream in(path, std::ios::binary);
      if (!in)
        return; // deal.II reports it
      // The declared subsection of each open level (nullptr: unknown).
      std::vector<const boost::property_tree::ptree *> stack{&declared};
      std::vector<std::string>                         names;
      std::string                                      line;
      unsigned                                         number = 0;
      while (std::getline(in, line))
        {
          ++number;
          std::string content = trim(line.substr(0, line.find('#')));
          while (!content.empty() && content.back() == '\\' &&
                 std::getline(in, line))
            {
              ++number;
              content.pop_back();
              content += " " + trim(line.substr(0, line.find('#')));
            }
          std::istringstream words(content);
          std::string        keyword, rest;
          words >> keyword;
          std::getline(words, rest);
          const std::string                  key   = lower(keyword);
          const boost::property_tree::ptree *level = stack.back();
          const std::string where = path + ":" + std::to_string(number);
          std::string       in_subsection;
          for (const std::string &s : names)
            in_subsection += (in_subsection.empty() ? "" : "/") + s;
          const std::string scope = in_subsection.empty() ?
                                      "at the top level" :
                                      "in subsection '" + in_subsection + "'";
          if (key == "subsection")
            {
              const std::string                  name  = trim(rest);
              const boost::property_tree::ptree *child = nullptr;
              std::vector<std::string>           candidates;
              if (level != nullptr)
                for (const auto &[n, node] : *level)
                  if (node.count("value") == 0)
                    {
                      candidates.push_back(n);
                      if (n == name)
                        child = &node;
                    }
              if (level != nullptr && child == nullptr)
                throw dem::Error(
                  where + ": there is no subsection '" + name + "' " + scope +
                  (candidates.empty() ?
                     std::string() :
                     "; the closest declared subsections are " +
                       quoted_list(closest_names(name, candidates, 3))));
              stack.push_back(child);
              names.push_back(name);
            }
          else if (key == "end")
            {
              if (stack.size() > 1)
                {
                  stack.pop_back();
                  names.pop_back();
                }
            }
          else if (key == "set" && level != nullptr)
            {
              const auto equal = rest.find('=');
              if (equal == std::string::npos)
                continue; // deal.II reports the malformed line
              const std::string        name = trim(rest.substr(0, equal));
              std::vector<std::string> candidates;
              bool                     found = false;
              for (const auto &[n, node] : *level)
                if (node.count("value") > 0)
                  {
                    candidates.push_back(n);
                    found = found || n == name;
                  }
              if (!found)
                throw dem::Error(
                  where + ": there is no entry '" + name + "' " + scope +
                  (candidates.empty() ?
                     std::string() :
                     "; the closest declared entries are " +
                       quoted_list(closest_names(name, candidates, 3))) +
                  " (demfem <command> --print-parameters lists them all)");
            }
        }
    }
  } // namespace


  void
  parse_parameter_file(dealii::ParameterHandler &prm, const std::string &path)
  {
    check_declared_names(prm, path);
    try
      {
        prm.parse_input(path, "", /*skip_undefined=*/false, true);
      }
    catch (const dealii::ExceptionBase &e)
      {
        std::ostringstream info;
        e.print_info(info);
        // deal.II's messages span several indented lines: make them one.
        std::string message;
        for (const char c : info.str())
          if (c == '\n' || c == ' ' || c == '\t')
            {
              if (!message.empty() && message.back() != ' ')
                message += ' ';
            }
          else
            message += c;
        throw dem::Error("parameter file '" + path + "': " + trim(message));
      }
  }


  std::string
  parameters_as_text(const dealii::ParameterHandler &prm)
  {
    std::ostringstream out;
    prm.print_parameters(out, dealii::ParameterHandler::ShortPRM);
    return out.str();
  }


  namespace
  {
    /// deal.II's pattern description in words.
    std::string
    allowed_values(const std::string &pattern)
    {
      std::smatch       m;
      const std::string inf = "MAX_DOUBLE";
      if (std::regex_match(pattern,
                           m,
                           std::regex(
                             R"(\[Double (\S+)\.\.\.(\S+) \(inclusive\)\])")))
        {
          const std::string lo = m[1], hi = m[2];
          if (lo == "-" + inf && hi == inf)
            return "a number";
          if (hi == inf)
            return "a number >= " + lo;
          return "a number in [" + lo + ", " + hi + "]";
        }
      if (std::regex_match(
            pattern,
            m,
            std::regex(R"(\[Integer range (\S+)\.\.\.(\S+) \(inclusive\)\])")))
        {
          const std::string lo = m[1], hi = m[2];
          if (hi == "2147483647")
            return "an integer >= " + lo;
          return "an integer in [" + lo + ", " + hi + "]";
        }
      if (std::regex_match(pattern, m, std::regex(R"(\[Selection (.*) \])")))
        {
          std::string choices = m[1];
          std::string out;
          for (const char c : choices)
            out += c == '|' ? std::string(" | ") : std::string(1, c);
          return out;
        }
      if (pattern == "[Bool]")
        return "true | false";
      if (pattern == "[Anything]")
        return "";
      return pattern;
    }

    void
    wrap_comment(std::ostream      &out,
                 const std::string &indent,
                 const std::string &text)
    {
      std::istringstream words(text);
      std::string        word, line;
      while (words >> word)
        {
          if (!line.empty() &&
              indent.size() + 2 + line.size() + 1 + word.size() > 79)
            {
              out << indent << "# " << line << '\n';
              line.clear();
            }
          line += (line.empty() ? "" : " ") + word;
        }
      if (!line.empty())
        out << indent << "# " << line << '\n';
    }

    void
    print_tree(std::ostream                      &out,
               const boost::property_tree::ptree &tree,
               const std::string                 &indent)
    {
      // Entries first, then subsections.
      for (const auto &[name, node] : tree)
        if (node.count("value") > 0)
          {
            wrap_comment(out, indent, node.get<std::string>("documentation"));
            const std::string allowed =
              allowed_values(node.get<std::string>("pattern_description"));
            if (!allowed.empty())
              wrap_comment(out, indent, "allowed: " + allowed);
            out << indent << "set " << name << " = "
                << node.get<std::string>("default_value") << "\n\n";
          }
      for (const auto &[name, node] : tree)
        if (node.count("value") == 0)
          {
            out << indent << "subsection " << name << '\n';
            print_tree(out, node, indent + "  ");
            out << indent << "end\n\n";
          }
    }
  } // namespace


  void
  print_documented_parameters(std::ostream                   &out,
                              const dealii::ParameterHandler &prm)
  {
    std::stringstream json;
    prm.print_parameters(json, dealii::ParameterHandler::JSON);
    boost::property_tree::ptree tree;
    boost::property_tree::read_json(json, tree);
    print_tree(out, tree, "");
  }


  bool
  is_auto(const std::string &text)
  {
    return lower(trim(text)) == "auto";
  }


  double
  parse_auto_or_number(const std::string &text,
                       const std::string &entry,
                       const double       min,
                       const double       max)
  {
    if (is_auto(text))
      return 0;
    double value;
    if (!parse_double(text, value) || !std::isfinite(value) || value < min ||
        value > max)
      {
        std::ostringstream message;
        message << "entry '" << entry << "' = '" << trim(text)
                << "': expected 'auto' or a number in [" << min << ", " << max
                << "]";
        throw dem::Error(message.str());
      }
    return value;
  }


  dem::Vec2
  parse_vector(const std::string &text, const std::string &entry)
  {
    const std::vector<std::string> parts = split(text, ',');
    dem::Vec2                      v;
    if (parts.size() != 2 || !parse_double(parts[0], v.x) ||
        !parse_double(parts[1], v.y) || !std::isfinite(v.x) ||
        !std::isfinite(v.y))
      throw dem::Error("entry '" + entry + "' = '" + trim(text) +
                       "': expected two finite numbers 'x, y'");
    return v;
  }


  std::vector<dem::Vec2>
  parse_points(const std::string &text, const std::string &entry)
  {
    std::vector<dem::Vec2> points;
    for (const std::string &part : split(text, ';'))
      {
        if (part.empty())
          throw dem::Error("entry '" + entry + "' = '" + trim(text) +
                           "': expected points 'x0,y0 ; x1,y1 ; ...'");
        points.push_back(parse_vector(part, entry));
      }
    return points;
  }


  std::vector<double>
  parse_number_list(const std::string &text,
                    const std::string &entry,
                    const double       min,
                    const double       max)
  {
    std::vector<double> values;
    if (trim(text).empty())
      return values;
    for (const std::string &part : split(text, ','))
      {
        double value;
        if (!parse_double(part, value) || !std::isfinite(value) ||
            value < min || value > max)
          {
            std::ostringstream message;
            message << "entry '" << entry << "' = '" << trim(text)
                    << "': expected a comma-separated list of numbers in ["
                    << min << ", " << max << "]";
            throw dem::Error(message.str());
          }
        values.push_back(value);
      }
    return values;
  }


  std::string
  directory_of(const std::string &path)
  {
    const auto slash = path.find_last_of('/');
    return slash == std::string::npos ? "." : path.substr(0, slash);
  }


  std::string
  resolve_path(const std::string &path, const std::string &directory)
  {
    if (path.empty() || path.front() == '/')
      return path;
    return directory + "/" + path;
  }
} // namespace cases
