// depvr-view: the interactive viewer (docs/viewer.md). `depvr view ...` runs it with the same
// arguments. The pair is read before Qt starts, so that a bad file or option gives the command
// line's one error line and exit status 2 without a display.
#include "depvrViewerApp.h"

int
main(int argc, char * argv[])
{
  return depvr::RunViewer(argc, argv);
}
