// A function run in a forked child, its messages read through a pipe (depvrChildProcess.h).
#include "depvrChildProcess.h"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <poll.h>
#include <sstream>
#include <stdexcept>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

namespace depvr
{
namespace io_detail
{
namespace
{
/** All of length bytes to fd; false when the reader has gone. */
bool
WriteAll(int fd, const void * data, uint64_t length)
{
  const char * p = static_cast<const char *>(data);
  while (length > 0)
  {
    const ssize_t n = ::write(fd, p, length > (uint64_t{ 1 } << 30) ? (std::size_t{ 1 } << 30) : length);
    if (n < 0 && errno == EINTR)
      continue;
    if (n <= 0)
      return false;
    p += n;
    length -= static_cast<uint64_t>(n);
  }
  return true;
}

/** Waits until fd can be read; false when nothing came for idleSeconds (0: wait for ever). */
bool
WaitReadable(int fd, double idleSeconds)
{
  if (idleSeconds <= 0.0)
    return true;
  struct pollfd p;
  p.fd = fd;
  p.events = POLLIN;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(idleSeconds);
  for (;;)
  {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    const int r = ::poll(&p, 1, static_cast<int>(std::max<long long>(0, left.count())));
    if (r > 0)
      return true; // data, or the end of the stream (POLLHUP): read() tells which
    if (r == 0)
      return false;
    if (errno != EINTR)
      return true; // let read() report the error
  }
}

/** All of length bytes from fd; false at the end of the stream, on an error, or when nothing came
 * for idleSeconds (then timedOut is set). */
bool
ReadAll(int fd, void * data, uint64_t length, double idleSeconds, bool & timedOut)
{
  char * p = static_cast<char *>(data);
  while (length > 0)
  {
    if (!WaitReadable(fd, idleSeconds))
    {
      timedOut = true;
      return false;
    }
    const ssize_t n = ::read(fd, p, length > (uint64_t{ 1 } << 30) ? (std::size_t{ 1 } << 30) : length);
    if (n < 0 && errno == EINTR)
      continue;
    if (n <= 0)
      return false;
    p += n;
    length -= static_cast<uint64_t>(n);
  }
  return true;
}
} // namespace

void
ChildProcess::Writer::Send(char kind, const void * data, uint64_t length)
{
  char header[1 + sizeof(uint64_t)];
  header[0] = kind;
  std::memcpy(header + 1, &length, sizeof(length));
  if (!WriteAll(m_Fd, header, sizeof(header)) || !WriteAll(m_Fd, data, length))
  {
    ::_exit(0); // the parent stopped reading: nothing is left to do
  }
}

namespace
{
// AddressSanitizer reserves its own address space: no cap on it.
#if defined(__SANITIZE_ADDRESS__)
constexpr bool kAddressSanitizer = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kAddressSanitizer = true;
#else
constexpr bool kAddressSanitizer = false;
#endif
#else
constexpr bool kAddressSanitizer = false;
#endif

/** Caps the address space at its present size plus allowance (Linux: /proc/self/statm). */
void
LimitAddressSpace(uint64_t allowance)
{
  FILE * statm = std::fopen("/proc/self/statm", "r");
  unsigned long long pages = 0;
  const bool known = statm && std::fscanf(statm, "%llu", &pages) == 1;
  if (statm)
    std::fclose(statm);
  if (known)
  {
    const uint64_t present = pages * static_cast<uint64_t>(::sysconf(_SC_PAGESIZE));
    struct rlimit limit;
    if (::getrlimit(RLIMIT_AS, &limit) == 0 &&
        (limit.rlim_max == RLIM_INFINITY || limit.rlim_max > present + allowance))
    {
      limit.rlim_cur = present + allowance;
      ::setrlimit(RLIMIT_AS, &limit);
    }
  }
}
} // namespace

ChildProcess::ChildProcess(const std::function<void(Writer &)> & work, uint64_t memoryAllowanceBytes,
                           double idleSeconds)
  : m_IdleSeconds(idleSeconds)
{
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0)
  {
    throw std::runtime_error(std::string("cannot create a pipe: ") + std::strerror(errno));
  }
  std::fflush(nullptr); // else the child's copy of an unwritten stdio buffer could be written twice
  m_Pid = ::fork();
  if (m_Pid < 0)
  {
    const int e = errno;
    ::close(fds[0]);
    ::close(fds[1]);
    throw std::runtime_error(std::string("cannot start a process: ") + std::strerror(e));
  }
  if (m_Pid == 0)
  {
    ::close(fds[0]);
    const int null = ::open("/dev/null", O_RDWR);
    if (null >= 0)
    {
      ::dup2(null, STDIN_FILENO);
      ::dup2(null, STDOUT_FILENO);
      ::dup2(null, STDERR_FILENO);
    }
    // A crash ends the child with its signal: not through handlers inherited from the parent
    // (libFuzzer's would save the input as a crash of the parent, a sanitizer's would report it).
    for (int s : { SIGPIPE, SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT })
    {
      ::signal(s, SIG_DFL);
    }
    if (memoryAllowanceBytes > 0 && !kAddressSanitizer)
    {
      LimitAddressSpace(memoryAllowanceBytes);
    }
    Writer writer(fds[1]);
    try
    {
      work(writer);
    }
    catch (const std::exception & e)
    {
      writer.Send('X', e.what());
    }
    catch (...)
    {
      writer.Send('X', "unknown exception");
    }
    ::_exit(0);
  }
  ::close(fds[1]);
  m_Fd = fds[0];
}

ChildProcess::~ChildProcess()
{
  if (m_Fd >= 0)
  {
    ::close(m_Fd);
  }
  if (m_Pid > 0)
  {
    ::kill(m_Pid, SIGKILL);
    int status;
    while (::waitpid(m_Pid, &status, 0) < 0 && errno == EINTR)
    {}
  }
}

bool
ChildProcess::ReadHeader(char & kind, uint64_t & length)
{
  char header[1 + sizeof(uint64_t)];
  if (m_Fd < 0 || !ReadAll(m_Fd, header, sizeof(header), m_IdleSeconds, m_TimedOut))
  {
    this->StopIfTimedOut();
    return false;
  }
  kind = header[0];
  std::memcpy(&length, header + 1, sizeof(length));
  return true;
}

bool
ChildProcess::ReadPayload(void * data, uint64_t length)
{
  if (m_Fd >= 0 && ReadAll(m_Fd, data, length, m_IdleSeconds, m_TimedOut))
  {
    return true;
  }
  this->StopIfTimedOut();
  return false;
}

void
ChildProcess::StopIfTimedOut()
{
  if (m_TimedOut && m_Pid > 0)
  {
    ::kill(m_Pid, SIGKILL); // hung: Wait() reaps it and says so
  }
}

bool
ChildProcess::ReadPayload(std::string & text, uint64_t length)
{
  constexpr uint64_t kLongestText = uint64_t{ 1 } << 28; // texts are headers, never voxels
  if (length > kLongestText)
  {
    return false;
  }
  text.resize(length);
  return ReadPayload(&text[0], length);
}

std::string
ChildProcess::Wait()
{
  if (m_Fd >= 0)
  {
    ::close(m_Fd); // a child still writing gets SIGPIPE (or EPIPE) and ends
    m_Fd = -1;
  }
  if (m_Pid <= 0)
  {
    return "was not started";
  }
  int status = 0;
  pid_t got;
  while ((got = ::waitpid(m_Pid, &status, 0)) < 0 && errno == EINTR)
  {}
  m_Pid = -1;
  if (got < 0)
  {
    return std::string("cannot be waited for: ") + std::strerror(errno);
  }
  if (m_TimedOut)
  {
    std::ostringstream how;
    how << "sent nothing for " << m_IdleSeconds << " s and was stopped";
    return how.str();
  }
  if (WIFSIGNALED(status))
  {
    const int s = WTERMSIG(status);
    return "killed by signal " + std::to_string(s) + " (" + ::strsignal(s) + ")";
  }
  if (WIFEXITED(status) && WEXITSTATUS(status) != 0)
  {
    return "exited with status " + std::to_string(WEXITSTATUS(status));
  }
  return "";
}

} // namespace io_detail
} // namespace depvr
