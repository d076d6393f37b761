// The command-line parsing every front end shares: argument vectors through CLI11, number
// lists, frame indices, and when to report progress (depvrCommandLineParsing.h).
#include "depvrCommandLineParsing.h"

#include "depvrError.h"
#include "itkMultiThreaderBase.h"
#include <cctype>
#include <cmath>
#include <iostream>
#include <sstream>
#include <unistd.h>

namespace depvr
{
bool
ParseArguments(CLI::App & app, const std::vector<std::string> & args)
{
  // CLI11 reads "" as 0 for numbers and as "not given" for texts: --saturation "" became a grey
  // picture and --transform "" no registration. An empty value is always a mistake.
  for (std::size_t i = 0; i < args.size(); ++i)
  {
    const std::string & a = args[i];
    const bool option = a.rfind("--", 0) == 0;
    if (option && a.size() > 2 && a.back() == '=' && a.find('=') == a.size() - 1)
    {
      throw UserError(a.substr(0, a.size() - 1), "empty value");
    }
    if (a.empty())
    {
      // After an option name (not a negative number such as -30, not --name=value).
      const std::string & p = i > 0 ? args[i - 1] : std::string();
      const bool afterOption = p.size() > 1 && p[0] == '-' && !std::isdigit(static_cast<unsigned char>(p[1])) &&
                               p[1] != '.' && p.find('=') == std::string::npos;
      throw UserError("arguments", afterOption ? "empty value after " + p : "an empty argument");
    }
  }
  std::vector<std::string> reversed(args.rbegin(), args.rend());
  try
  {
    app.parse(reversed);
  }
  catch (const CLI::CallForHelp &)
  {
    std::cout << app.help();
    return false;
  }
  return true;
}

CLI::Option *
AddFrameOption(CLI::App & app, const std::string & name, uint64_t & frame, const std::string & description)
{
  const CLI::Validator index(
    [](std::string & text) -> std::string {
      const auto first = text.find_first_not_of(" \t");
      if (first != std::string::npos && text[first] == '-')
        return "must be a frame index, 0 or more (got " + text + ")";
      return std::string();
    },
    "FRAME");
  return app.add_option(name, frame, description)->check(index)->capture_default_str();
}

std::vector<double>
ParseNumberList(const std::string & text, std::size_t count, const std::string & option)
{
  std::vector<double> values;
  std::stringstream stream(text);
  std::string item;
  while (std::getline(stream, item, ','))
  {
    std::size_t used = 0;
    double v = 0.0;
    try
    {
      v = std::stod(item, &used);
    }
    catch (const std::exception &)
    {
      used = 0;
    }
    // std::stod also reads hexadecimal ("0x10" as 16): not a number a user means here.
    const bool hex = item.find_first_of("xXpP") != std::string::npos;
    if (used == 0 || used != item.size() || !std::isfinite(v) || hex)
    {
      throw UserError(option, "'" + text + "' is not a list of " + std::to_string(count) + " numbers");
    }
    values.push_back(v);
  }
  if (values.size() != count || (!text.empty() && text.back() == ','))
  {
    throw UserError(option, "'" + text + "' is not a list of " + std::to_string(count) + " numbers");
  }
  return values;
}

void
CheckThreadCount(unsigned int threads)
{
  const unsigned int most = itk::MultiThreaderBase::GetGlobalMaximumNumberOfThreads();
  if (threads > most)
  {
    throw UserError("--threads", std::to_string(threads) + " is more than ITK's maximum of " + std::to_string(most) +
                                   " worker threads");
  }
}

bool
ProgressWanted(bool forced)
{
  return forced || ::isatty(STDERR_FILENO);
}

} // namespace depvr
