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
} // namespace dem

#endif
