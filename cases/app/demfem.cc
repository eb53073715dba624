// demfem: the command-line driver. Sub-commands are added as they land.
#include <iostream>

int
main()
{
  std::cout << "demfem\n";
  return 0;
}
