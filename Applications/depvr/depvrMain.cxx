#include "depvrCommands.h"

int
main(int argc, char * argv[])
{
  return depvr::RunMain(std::vector<std::string>(argv + 1, argv + argc));
}
