#ifndef depvrScene_h
#define depvrScene_h

#include "CLI/CLI.hpp"
#include <string>
#include <vector>

namespace depvr
{
/** Applies a --scene FILE.json found in args: its keys are long option names, its values
 * strings, numbers, booleans (on/off, or a flag's presence) or arrays (joined by commas).
 * Returns the arguments with the scene's options placed first and the ones given on the
 * command line left to override them. Throws UserError for unreadable or malformed JSON and
 * unknown keys. */
std::vector<std::string>
ExpandScene(const CLI::App & app, const std::vector<std::string> & args);

} // namespace depvr

#endif
