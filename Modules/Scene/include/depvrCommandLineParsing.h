#ifndef depvrCommandLineParsing_h
#define depvrCommandLineParsing_h

#include "CLI/CLI.hpp"
#include <array>
#include <cstdint>
#include <string>
#include <vector>

/** \file depvrCommandLineParsing.h
 * The parsing of command-line arguments that the render description (depvrRenderDescription.h) and
 * every command share. */
namespace depvr
{
/** CLI11 parse of an argument vector given in natural order. Returns false when --help was
 * asked for (the help is then printed on stdout). */
bool
ParseArguments(CLI::App & app, const std::vector<std::string> & args);

/** "a,b,c" -> numbers, with the option named in errors. */
std::vector<double>
ParseNumberList(const std::string & text, std::size_t count, const std::string & option);

/** Adds a frame index option (default 0) of every command that reads 4D files. It refuses
 * negative values itself: CLI11 reads "-1" into an unsigned 64-bit number as
 * 18446744073709551615, and its range check prints the largest double in full. */
CLI::Option *
AddFrameOption(CLI::App & app, const std::string & name, uint64_t & frame, const std::string & description);

/** Refuses a thread count above ITK's maximum (itk::MultiThreaderBase, 128 in Debian's ITK 5.2),
 * which ITK would silently lower while the sidecar recorded the number asked for; 0 (all cores)
 * and anything up to the maximum pass. Throws UserError naming "--threads". */
void
CheckThreadCount(unsigned int threads);

/** True when progress should be printed: stderr is a terminal, or forced. */
bool
ProgressWanted(bool forced);

} // namespace depvr

#endif
