#ifndef depvrProgressPrinter_h
#define depvrProgressPrinter_h

#include "itkCommand.h"
#include "itkProcessObject.h"
#include <iostream>

namespace depvr
{
/** \class ProgressPrinter
 * \brief Prints "rendering NN%" on stderr as the filter reports progress.
 *
 * Observe a filter's itk::ProgressEvent and itk::EndEvent with it; it rewrites one line with a
 * carriage return and ends it at 100%.
 * \ingroup depvrScene */
class ProgressPrinter : public itk::Command
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(ProgressPrinter);
  using Self = ProgressPrinter;
  using Pointer = itk::SmartPointer<Self>;
  itkNewMacro(Self);
  /** Prints the caller's progress (the const overload's). */
  void
  Execute(itk::Object * caller, const itk::EventObject & event) override
  {
    Execute(static_cast<const itk::Object *>(caller), event);
  }
  /** Prints the progress of `caller`, a process object, when its whole percent changed; "rendering 100%" and a newline on EndEvent. */
  void
  Execute(const itk::Object * caller, const itk::EventObject & event) override
  {
    const auto * process = dynamic_cast<const itk::ProcessObject *>(caller);
    if (!process)
    {
      return;
    }
    const int percent = static_cast<int>(100.0f * process->GetProgress());
    if (itk::EndEvent().CheckEvent(&event))
    {
      std::cerr << "\rrendering 100%" << std::endl;
      return;
    }
    if (percent != m_Last)
    {
      m_Last = percent;
      std::cerr << "\rrendering " << percent << "%" << std::flush;
    }
  }

protected:
  ProgressPrinter() = default;

private:
  int m_Last{ -1 };
};

} // namespace depvr

#endif
