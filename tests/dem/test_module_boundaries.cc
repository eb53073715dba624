// dem/ is a plain C++17 library: no file under dem/ may include deal.II
// (doc/design.md §3). The test reads every file of the module.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

TEST(ModuleBoundaries, DemNeverIncludesDealII)
{
  namespace fs  = std::filesystem;
  std::size_t n = 0;
  for (const auto &entry :
       fs::recursive_directory_iterator(fs::path(DEMFEM_SOURCE_DIR) / "dem"))
    {
      if (!entry.is_regular_file())
        continue;
      std::ifstream      in(entry.path());
      std::ostringstream text;
      text << in.rdbuf();
      EXPECT_EQ(text.str().find("deal.II/"), std::string::npos) << entry.path();
      EXPECT_EQ(text.str().find("dealii::"), std::string::npos) << entry.path();
      ++n;
    }
  EXPECT_GT(n, 10u);
}
