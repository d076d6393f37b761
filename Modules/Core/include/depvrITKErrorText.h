#ifndef depvrITKErrorText_h
#define depvrITKErrorText_h

#include "itkMacro.h"
#include <string>

namespace depvr
{
/** \brief The text of an ITK exception as one line a user can read.
 *
 * ITK's descriptions read "ITK ERROR: TxtTransformIOTemplate(0x5589821c1b10): Tags must be
 * delimited by :", sometimes over several lines. What the user needs is the last part: the
 * "ITK ERROR:" prefix and an object's class name with its heap address are dropped (the address
 * changes from run to run, so messages could not be compared or searched for), as is any other
 * "(0x...)" address, and only the first non-empty line is kept, without a trailing full stop.
 * An empty result becomes \p fallback.
 * \ingroup depvrCore */
std::string
ITKErrorText(const itk::ExceptionObject & e, const std::string & fallback = "unknown ITK error");

/** The same cleaning for a description already taken out of an exception. */
std::string
ITKErrorText(const std::string & description, const std::string & fallback = "unknown ITK error");

} // namespace depvr

#endif
