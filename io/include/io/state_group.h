#ifndef io_state_group_h
#define io_state_group_h

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace io
{
  /**
   * One layer's part of a checkpoint: named datasets of doubles, unsigned
   * integers and byte strings, and named sub-groups. Each layer saves and
   * loads its own state in its own group (the run's cursor and history, the
   * boundary, the coupler and the FE body inside it), mostly through the
   * field tables of its records (io/fields.h); a checkpoint file holds the
   * tree as HDF5 groups and datasets of the same names.
   *
   * Names are any non-empty text without '/' and other than ".".
   */
  struct StateGroup
  {
    std::map<std::string, std::vector<double>>        reals;
    std::map<std::string, std::vector<std::uint64_t>> integers;
    /// Byte strings: any bytes, NUL included.
    std::map<std::string, std::string> strings;
    std::map<std::string, StateGroup>  groups;

    /// The sub-group `name`, created if it does not exist.
    StateGroup &
    group(const std::string &name)
    {
      return groups[name];
    }

    /// The sub-group `name`; dem::Error naming `where` if it is missing.
    const StateGroup &
    group(const std::string &name, const std::string &where) const;

    /// The dataset `name`; dem::Error naming `where` if it is missing.
    const std::vector<double> &
    real(const std::string &name, const std::string &where) const;

    const std::vector<std::uint64_t> &
    integer(const std::string &name, const std::string &where) const;

    const std::string &
    string(const std::string &name, const std::string &where) const;

    bool
    operator==(const StateGroup &other) const
    {
      return reals == other.reals && integers == other.integers &&
             strings == other.strings && groups == other.groups;
    }
  };
} // namespace io

#endif
