#ifndef depvrError_h
#define depvrError_h

#include <stdexcept>
#include <string>

namespace depvr
{
/** \brief A problem with what the user gave (an option, a file, its contents): the command
 * line reports it as "depvr: error: <what>: <why>" and exits 2. Anything else is internal. */
class UserError : public std::runtime_error
{
public:
  UserError(const std::string & what, const std::string & why)
    : std::runtime_error(what + ": " + why)
  {}
};

} // namespace depvr

#endif
