#ifndef depvrChildProcess_h
#define depvrChildProcess_h

// Private to Modules/IO/src: running a library that may abort the process (GDCM asserts, and
// crashes on files it was never tested on) in a child process, so that the worst a file can do
// is end that child. The child writes messages to a pipe: a kind byte, a 64-bit length, the bytes.

#include <cstdint>
#include <functional>
#include <string>
#include <sys/types.h>

namespace depvr
{
namespace io_detail
{
/** \class ChildProcess
 * \brief Runs a function in a forked child and reads what it sends.
 *
 * The child has stdout and stderr on /dev/null (the libraries it runs print their own
 * diagnostics, and depvr's contract is one error line), runs the function, and ends with
 * _exit(0): no atexit handler, static destructor or stdio buffer of the parent runs twice. An
 * exception escaping the function is sent as a message of kind 'X' with its what(). The child is
 * single-threaded: fork copies only the calling thread, so the function must not wait for the
 * parent's threads (ITK's pool); a library that starts its own threads in the child is fine.
 *
 * The destructor kills (SIGKILL) and reaps a child still running, so an exception in the parent
 * leaves no process behind. */
class ChildProcess
{
public:
  /** The child's end of the pipe. */
  class Writer
  {
  public:
    explicit Writer(int fd)
      : m_Fd(fd)
    {}
    void
    Send(char kind, const void * data, uint64_t length);
    void
    Send(char kind, const std::string & text)
    {
      Send(kind, text.data(), text.size());
    }

  private:
    int m_Fd;
  };

  /** Forks and runs work(writer) in the child. memoryAllowanceBytes > 0 caps the child's address
   * space at what it inherited plus that many bytes (RLIMIT_AS), so that a corrupt length field
   * makes an allocation fail at once (std::bad_alloc) instead of filling gigabytes.
   * idleSeconds > 0 bounds how long a read waits for the child's next bytes: a child that sends
   * nothing for that long (a library looping on a crafted file) is killed, the read returns
   * false and Wait() says "sent nothing for N s and was stopped"; 0 waits for ever. Throws
   * std::runtime_error when the system cannot create the process or the pipe. */
  explicit ChildProcess(const std::function<void(Writer &)> & work, uint64_t memoryAllowanceBytes = 0,
                        double idleSeconds = kDefaultIdleSeconds);

  /** GDCM parses or decodes one file, and sends one message per file, in well under a second on
   * the largest files seen; a minute without a message is a hang, not a slow disk. */
  static constexpr double kDefaultIdleSeconds = 60.0;
  ~ChildProcess();
  ChildProcess(const ChildProcess &) = delete;
  ChildProcess &
  operator=(const ChildProcess &) = delete;

  /** The next message's kind and length; false when the child closed the pipe (it ended). */
  bool
  ReadHeader(char & kind, uint64_t & length);
  /** A message's bytes; false when the pipe ended before length bytes came. */
  bool
  ReadPayload(void * data, uint64_t length);
  bool
  ReadPayload(std::string & text, uint64_t length);

  /** Waits for the child to end: "" when it exited with status 0, else how it ended, e.g.
   * "killed by signal 6 (Aborted)". */
  std::string
  Wait();

private:
  void
  StopIfTimedOut();

  pid_t m_Pid{ -1 };
  int m_Fd{ -1 };
  double m_IdleSeconds{ kDefaultIdleSeconds };
  bool m_TimedOut{ false };
};

} // namespace io_detail
} // namespace depvr

#endif
