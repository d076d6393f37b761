#ifndef depvrCommands_h
#define depvrCommands_h

#include <string>
#include <vector>

namespace depvr
{
/** Exit statuses of the command line (DESIGN.md 3). */
constexpr int kExitSuccess = 0;
constexpr int kExitInternalError = 1;
constexpr int kExitUsage = 2;

/** The whole command line: args[0] is the subcommand. Never throws; prints
 * "depvr: error: ..." on stderr and returns kExitUsage or kExitInternalError. */
int
RunMain(const std::vector<std::string> & args);

/** Subcommands; args exclude the subcommand name. They throw depvr::UserError for bad input and
 * CLI::ParseError for bad options, which RunMain reports. */
int
RunRender(const std::vector<std::string> & args);
int
RunPhantom(const std::vector<std::string> & args);
int
RunInfo(const std::vector<std::string> & args);
int
RunBench(const std::vector<std::string> & args);
int
RunRegister(const std::vector<std::string> & args);
int
RunSimulatePET(const std::vector<std::string> & args);
int
RunPick(const std::vector<std::string> & args);
int
RunSlices(const std::vector<std::string> & args);
/** depvr view: replaces the process by depvr-view (beside this executable) with the same arguments. */
int
RunView(const std::vector<std::string> & args);
int
RunFigures(const std::vector<std::string> & args);
int
RunColorMapMetrics(const std::vector<std::string> & args);
int
RunCohort(const std::vector<std::string> & args);

} // namespace depvr

#endif
