#ifndef io_json_writer_h
#define io_json_writer_h

#include <cmath>
#include <ostream>
#include <sstream>
#include <string>
#include <vector>

namespace io
{
  /**
   * A JSON object written member by member (run.json, model.json,
   * comparison.json): one member per line, indented by two spaces per
   * level, numbers with 17 significant digits (they read back to the same
   * double) and `null` for a number that is not finite, strings escaped.
   * An object opened with `inline_object` is written on one line.
   *
   * @code
   *   io::JsonWriter json(file.stream());
   *   json.number("amplitude", 2e-5).text("boundary", "rigid");
   *   json.begin_object("build").text("compiler", "GNU 12").end_object();
   *   json.end();   // the closing brace and a newline
   * @endcode
   */
  class JsonWriter
  {
  public:
    explicit JsonWriter(std::ostream &out)
      : out(out)
    {
      out << '{';
    }

    JsonWriter &
    number(const std::string &key, const double value)
    {
      member(key) << number_text(value);
      return *this;
    }

    template <typename Integer>
    JsonWriter &
    integer(const std::string &key, const Integer value)
    {
      member(key) << value;
      return *this;
    }

    JsonWriter &
    boolean(const std::string &key, const bool value)
    {
      member(key) << (value ? "true" : "false");
      return *this;
    }

    JsonWriter &
    text(const std::string &key, const std::string &value)
    {
      member(key) << quoted(value);
      return *this;
    }

    JsonWriter &
    numbers(const std::string &key, const std::vector<double> &values)
    {
      std::ostream &o = member(key);
      o << '[';
      for (std::size_t k = 0; k < values.size(); ++k)
        o << (k ? ", " : "") << number_text(values[k]);
      o << ']';
      return *this;
    }

    JsonWriter &
    texts(const std::string &key, const std::vector<std::string> &values)
    {
      std::ostream &o = member(key);
      o << '[';
      for (std::size_t k = 0; k < values.size(); ++k)
        o << (k ? ", " : "") << quoted(values[k]);
      o << ']';
      return *this;
    }

    /// A nested object; its members follow until end_object().
    JsonWriter &
    begin_object(const std::string &key)
    {
      member(key) << '{';
      levels.push_back({false, false});
      return *this;
    }

    /// A nested object written on one line: {"a": 1, "b": "x"}.
    JsonWriter &
    inline_object(const std::string &key)
    {
      member(key) << '{';
      levels.push_back({false, true});
      return *this;
    }

    JsonWriter &
    end_object()
    {
      close_level();
      return *this;
    }

    /// Closes the outermost object (and any left open) with a newline.
    void
    end()
    {
      while (!levels.empty())
        close_level();
      close_level();
      out << '\n';
    }

    /// A number as JSON writes it: 17 significant digits, or null.
    static std::string
    number_text(const double value)
    {
      if (!std::isfinite(value))
        return "null";
      std::ostringstream s;
      s.precision(17);
      s << value;
      return s.str();
    }

    static std::string
    quoted(const std::string &text)
    {
      std::string q = "\"";
      for (const char c : text)
        switch (c)
          {
            case '"':
              q += "\\\"";
              break;
            case '\\':
              q += "\\\\";
              break;
            case '\n':
              q += "\\n";
              break;
            case '\t':
              q += "\\t";
              break;
            default:
              if (static_cast<unsigned char>(c) >= 0x20)
                q += c;
          }
      return q + '"';
    }

  private:
    struct Level
    {
      bool has_members;
      bool inline_members;
    };

    std::ostream &
    member(const std::string &key)
    {
      Level &level = current();
      if (level.inline_members)
        out << (level.has_members ? ", " : "");
      else
        out << (level.has_members ? ",\n" : "\n") << indent();
      level.has_members = true;
      out << quoted(key) << ": ";
      return out;
    }

    /// Closes the innermost open object: its brace goes on a line of its
    /// own at the indentation of the member that opened it.
    void
    close_level()
    {
      const Level       level = current();
      const std::size_t depth = levels.size() + 1;
      if (!levels.empty())
        levels.pop_back();
      if (!level.inline_members && level.has_members)
        out << '\n' << std::string(2 * (depth - 1), ' ');
      out << '}';
    }

    Level &
    current()
    {
      return levels.empty() ? outermost : levels.back();
    }

    /// The indentation of the members of the innermost open object.
    std::string
    indent() const
    {
      return std::string(2 * (levels.size() + 1), ' ');
    }

    std::ostream      &out;
    Level              outermost{false, false};
    std::vector<Level> levels;
  };
} // namespace io

#endif
