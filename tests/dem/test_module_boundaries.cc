// The layering of the modules (doc/design.md §3), in every direction: each
// module includes only the modules below it.
//
//   cases     → coupling, fem (deal.II-free headers only), io, dem
//   coupling  → fem, io, dem
//   io        → dem
//   fem       → (deal.II only)
//   dem       → (nothing of the project, never deal.II)
//
// The test reads every source and header of the modules and checks each
// #include line (and, for dem/, any use of dealii::).

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace
{
  namespace fs = std::filesystem;

  const fs::path root(DEMFEM_SOURCE_DIR);

  std::string
  read(const fs::path &file)
  {
    std::ifstream      in(file);
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
  }

  /// The files of a module, with their text.
  std::map<fs::path, std::string>
  files_of(const std::string &module)
  {
    std::map<fs::path, std::string> files;
    for (const auto &entry : fs::recursive_directory_iterator(root / module))
      if (entry.is_regular_file() && (entry.path().extension() == ".h" ||
                                      entry.path().extension() == ".cc"))
        files[entry.path()] = read(entry.path());
    return files;
  }

  /// The targets of the #include lines of a text: <a/b.h> as "a/b.h",
  /// "x.h" as "\"x.h".
  std::vector<std::string>
  includes(const std::string &text)
  {
    static const std::regex  line(R"(^\s*#\s*include\s*([<"])([^>"]+)[>"])");
    std::vector<std::string> found;
    std::istringstream       in(text);
    std::string              l;
    std::smatch              m;
    while (std::getline(in, l))
      if (std::regex_search(l, m, line))
        found.push_back(m[1] == "<" ? m[2].str() : "\"" + m[2].str());
    return found;
  }

  /// The project module a <module/...> include belongs to, or "".
  std::string
  module_of(const std::string &include)
  {
    static const std::set<std::string> modules = {
      "dem", "io", "fem", "coupling", "cases", "deal.II"};
    const std::string first = include.substr(0, include.find('/'));
    return include.find('/') != std::string::npos && modules.count(first) ?
             first :
             "";
  }

  /// Every include of `module` that reaches a module it may not use, or
  /// another module's private sources; "" if there is none.
  std::string
  violations(const std::string &module, const std::set<std::string> &allowed)
  {
    std::string found;
    for (const auto &[file, text] : files_of(module))
      for (const std::string &include : includes(text))
        {
          const std::string target = module_of(include);
          const bool        quoted = include[0] == '"';
          if ((!target.empty() && target != module && !allowed.count(target)) ||
              (quoted && include.find("..") != std::string::npos))
            found += fs::relative(file, root).string() + ": " + include + "\n";
        }
    return found;
  }
} // namespace


TEST(ModuleBoundaries, DemIncludesNothingOfTheProjectNorDealII)
{
  EXPECT_EQ(violations("dem", {}), "");
  std::size_t n = 0;
  for (const auto &[file, text] : files_of("dem"))
    {
      EXPECT_EQ(text.find("dealii::"), std::string::npos) << file;
      ++n;
    }
  EXPECT_GT(n, 10u);
}


TEST(ModuleBoundaries, IoIncludesOnlyDem)
{
  EXPECT_EQ(violations("io", {"dem"}), "");
}


TEST(ModuleBoundaries, FemIncludesOnlyDealII)
{
  EXPECT_EQ(violations("fem", {"deal.II"}), "");
}


TEST(ModuleBoundaries, CouplingIncludesNoCases)
{
  EXPECT_EQ(violations("coupling", {"dem", "io", "fem", "deal.II"}), "");
}


TEST(ModuleBoundaries, CasesSeesFemOnlyThroughItsDealIIFreeHeaders)
{
  EXPECT_EQ(violations("cases", {"dem", "io", "fem", "coupling", "deal.II"}),
            "");
  // Every fem header that cases or coupling's public headers include is
  // free of deal.II: the FE internals stay inside fem/.
  std::string found;
  for (const std::string &module : {"cases", "coupling/include"})
    for (const auto &[file, text] : files_of(module))
      for (const std::string &include : includes(text))
        if (module_of(include) == "fem" &&
            read(root / "fem/include" / include).find("deal.II/") !=
              std::string::npos)
          found += fs::relative(file, root).string() + ": " + include + "\n";
  EXPECT_EQ(found, "");
}


TEST(ModuleBoundaries, TheCheckFindsAForbiddenInclude)
{
  // The check itself can fail: "dem" may not include "io".
  const fs::path probe = root / "dem/source/module_boundary_probe.cc";
  {
    std::ofstream out(probe);
    out << "#include <io/checkpoint.h>\n#include \"../../fem/source/x.h\"\n";
  }
  const std::string found = violations("dem", {});
  fs::remove(probe);
  EXPECT_NE(found.find("io/checkpoint.h"), std::string::npos) << found;
  EXPECT_NE(found.find("fem/source/x.h"), std::string::npos) << found;
}
