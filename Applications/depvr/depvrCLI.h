#ifndef depvrCLI_h
#define depvrCLI_h

// The commands' shared parsing lives with the render description (Modules/Scene).
#include "depvrCommandLineParsing.h"

#endif
