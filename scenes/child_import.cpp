// child_import.cpp — fork, import in the child, arrays back through a pipe;
// see child_import.h.
//
// Wire format, child to parent, native byte order (both ends are this
// binary): one status byte, then
//   'M' (a mesh): uint64 position count, normal count, index count, then the
//                 three arrays' bytes;
//   'E' (an error): the message up to the end of the stream;
//   'O' (out of memory): nothing.
#include "scenes/child_import.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <exception>
#include <new>
#include <string>
#include <vector>

namespace tessera::scenes {
namespace {

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
constexpr bool kSanitized = true;
#else
constexpr bool kSanitized = false;
#endif

// The child's side: write everything or give up (the parent then sees a
// short stream and reports it).
bool writeAll(int fd, const void* data, std::size_t size) {
  const char* p = static_cast<const char*>(data);
  while (size > 0) {
    const ssize_t n = ::write(fd, p, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    p += n;
    size -= std::size_t(n);
  }
  return true;
}

// The child's address space so far (VmSize), from /proc/self/statm's first field (pages).
std::uint64_t currentAddressSpace() {
  std::FILE* f = std::fopen("/proc/self/statm", "r");
  if (f == nullptr) return 0;
  unsigned long long pages = 0;
  const int got = std::fscanf(f, "%llu", &pages);
  std::fclose(f);
  return got == 1 ? pages * std::uint64_t(::sysconf(_SC_PAGE_SIZE)) : 0;
}

[[noreturn]] void runChild(int fd, const std::function<shading::Mesh()>& import, const ChildLimits& limits,
                           const std::string& stripPrefix) {
  if (limits.memoryBytes > 0 && !kSanitized) {
    const rlim_t cap = rlim_t(currentAddressSpace() + limits.memoryBytes);
    const struct rlimit limit = {cap, cap};
    ::setrlimit(RLIMIT_AS, &limit);  // best effort: without it only the time limit holds
  }
  char status = 'E';
  std::string message;
  try {
    const shading::Mesh mesh = import();
    const std::uint64_t counts[3] = {mesh.positions.size(), mesh.normals.size(), mesh.indices.size()};
    status = 'M';
    const bool ok = writeAll(fd, &status, 1) && writeAll(fd, counts, sizeof counts) &&
                    writeAll(fd, mesh.positions.data(), mesh.positions.size() * sizeof(glm::vec3)) &&
                    writeAll(fd, mesh.normals.data(), mesh.normals.size() * sizeof(glm::vec3)) &&
                    writeAll(fd, mesh.indices.data(), mesh.indices.size() * sizeof(std::uint32_t));
    ::_exit(ok ? 0 : 3);
  } catch (const std::bad_alloc&) {
    status = 'O';
  } catch (const std::exception& e) {
    message = e.what();
    if (message.compare(0, stripPrefix.size(), stripPrefix) == 0) message.erase(0, stripPrefix.size());
  } catch (...) {
    message = "cannot import: unknown error";
  }
  const bool ok = writeAll(fd, &status, 1) && writeAll(fd, message.data(), message.size());
  ::_exit(ok ? 0 : 3);
}

// The parent's side: reads until EOF or the deadline.
class PipeReader {
 public:
  PipeReader(int fd, std::chrono::steady_clock::time_point deadline) : fd_(fd), deadline_(deadline) {}
  bool timedOut() const { return timedOut_; }
  // Reads exactly `size` bytes; false on EOF, an error or the deadline.
  bool read(void* data, std::size_t size) {
    char* p = static_cast<char*>(data);
    while (size > 0) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline_ - std::chrono::steady_clock::now());
      if (left.count() <= 0) {
        timedOut_ = true;
        return false;
      }
      struct pollfd pfd = {fd_, POLLIN, 0};
      const int ready = ::poll(&pfd, 1, int(std::min<long long>(left.count(), 1000)));
      if (ready < 0 && errno == EINTR) continue;
      if (ready < 0) return false;
      if (ready == 0) continue;
      const ssize_t n = ::read(fd_, p, size);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) return false;
      p += n;
      size -= std::size_t(n);
    }
    return true;
  }
  // The rest of the stream (an error message: short).
  std::string rest() {
    std::string text;
    char c;
    while (text.size() < 64 * 1024 && read(&c, 1)) text += c;
    return text;
  }

 private:
  int fd_;
  std::chrono::steady_clock::time_point deadline_;
  bool timedOut_ = false;
};

std::string describeSignal(int sig) {
  const char* name = sigabbrev_np(sig);
  return "signal " + std::to_string(sig) + (name != nullptr ? std::string(", SIG") + name : std::string());
}

template <class T>
bool readArray(PipeReader& in, std::vector<T>& out, std::uint64_t count) {
  out.resize(std::size_t(count));
  return in.read(out.data(), out.size() * sizeof(T));
}

}  // namespace

shading::Mesh importInChild(const std::function<shading::Mesh()>& import, const ChildLimits& limits,
                            const std::string& stripPrefix) {
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) throw ChildImportError(std::string("cannot create a pipe: ") + std::strerror(errno));
  std::fflush(nullptr);  // nothing buffered is written twice by the child
  const pid_t pid = ::fork();
  if (pid < 0) {
    const int error = errno;
    ::close(fds[0]);
    ::close(fds[1]);
    throw ChildImportError(std::string("cannot start the import process: ") + std::strerror(error));
  }
  if (pid == 0) {
    ::close(fds[0]);
    runChild(fds[1], import, limits, stripPrefix);
  }
  ::close(fds[1]);
  const auto deadline = std::chrono::steady_clock::now() +
                        std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                            std::chrono::duration<double>(limits.seconds));
  PipeReader in(fds[0], deadline);
  char status = 0;
  shading::Mesh mesh;
  std::string message;
  bool complete = false;
  try {
    if (in.read(&status, 1)) {
      if (status == 'M') {
        std::uint64_t counts[3];
        complete = in.read(counts, sizeof counts) && readArray(in, mesh.positions, counts[0]) &&
                   readArray(in, mesh.normals, counts[1]) && readArray(in, mesh.indices, counts[2]);
      } else if (status == 'E' || status == 'O') {
        message = in.rest();
        complete = !in.timedOut();
      }
    }
  } catch (...) {  // std::bad_alloc for the arrays: stop the child before passing it on
    ::kill(pid, SIGKILL);
    ::waitpid(pid, nullptr, 0);
    ::close(fds[0]);
    throw;
  }
  if (in.timedOut()) ::kill(pid, SIGKILL);
  ::close(fds[0]);
  int wstatus = 0;
  while (::waitpid(pid, &wstatus, 0) < 0 && errno == EINTR) {
  }
  if (in.timedOut()) {
    char seconds[32];
    // Whole seconds from 10 s on (the default limits carry a per-byte fraction).
    std::snprintf(seconds, sizeof seconds, limits.seconds >= 10 ? "%.0f" : "%g", limits.seconds);
    throw ChildImportError(std::string("the importer did not finish within ") + seconds +
                           " s and was stopped (assimp loops on some malformed files)");
  }
  if (WIFSIGNALED(wstatus)) {
    throw ChildImportError("the importer crashed on this file (" + describeSignal(WTERMSIG(wstatus)) + ")");
  }
  if (!complete || !WIFEXITED(wstatus) || WEXITSTATUS(wstatus) != 0) {
    throw ChildImportError("the importer failed on this file (exit status " +
                           std::to_string(WIFEXITED(wstatus) ? WEXITSTATUS(wstatus) : -1) + ", no mesh sent back)");
  }
  if (status == 'O') throw ChildImportError("out of memory while loading it");
  if (status == 'E') throw ChildImportError(message);
  return mesh;
}

}  // namespace tessera::scenes
