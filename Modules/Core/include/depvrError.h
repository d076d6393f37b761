#ifndef depvrError_h
#define depvrError_h

#include <stdexcept>
#include <string>

namespace depvr
{
/** \brief A problem with what the user gave (an option, a file, its contents): the command
 * line reports it as "depvr: error: <what>: <why>" and exits 2. Anything else is internal.
 * \ingroup depvrCore */
class UserError : public std::runtime_error
{
public:
  /** The error "<what>: <why>": what is the option or file, why what is wrong with it. */
  UserError(const std::string & what, const std::string & why)
    : std::runtime_error(what + ": " + why)
  {}
};

} // namespace depvr

#endif
