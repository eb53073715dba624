#ifndef dem_exceptions_h
#define dem_exceptions_h

#include <stdexcept>
#include <string>

namespace dem
{
  /**
   * The error every part of the DEM throws for bad input or a run that cannot
   * go on. The message says what is wrong, where, and what is allowed.
   */
  class Error : public std::runtime_error
  {
  public:
    explicit Error(const std::string &message)
      : std::runtime_error(message)
    {}
  };

  /**
   * The initial state overlaps beyond the accepted tolerance (thrown by the
   * System constructor): the ids let the caller name the input lines.
   */
  class InitialOverlapError : public Error
  {
  public:
    InitialOverlapError(const std::string &message,
                        const unsigned     id_a,
                        const unsigned     id_b,
                        const bool         wall,
                        const double       fraction)
      : Error(message)
      , id_a(id_a)
      , id_b(id_b)
      , wall(wall)
      , fraction(fraction)
    {}

    /// Persistent particle ids; for a wall id_b is the wall index.
    unsigned id_a, id_b;
    bool     wall;
    double   fraction;
  };
} // namespace dem

#endif
