#include <dem/exceptions.h>

#include <io/state_group.h>

namespace io
{
  namespace
  {
    template <typename Map>
    const typename Map::mapped_type &
    find(const Map         &map,
         const std::string &name,
         const std::string &kind,
         const std::string &where)
    {
      const auto it = map.find(name);
      if (it == map.end())
        throw dem::Error(where + ": the " + kind + " '" + name +
                         "' is missing");
      return it->second;
    }
  } // namespace


  const StateGroup &
  StateGroup::group(const std::string &name, const std::string &where) const
  {
    return find(groups, name, "group", where);
  }


  const std::vector<double> &
  StateGroup::real(const std::string &name, const std::string &where) const
  {
    return find(reals, name, "dataset", where);
  }


  const std::vector<std::uint64_t> &
  StateGroup::integer(const std::string &name, const std::string &where) const
  {
    return find(integers, name, "dataset", where);
  }


  const std::string &
  StateGroup::string(const std::string &name, const std::string &where) const
  {
    return find(strings, name, "dataset", where);
  }
} // namespace io
