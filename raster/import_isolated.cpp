#include "import_isolated.hpp"

#include <spanshade_raster/error.hpp>

#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdint>
#include <cstring>
#include <string>

namespace spanshade::raster {
namespace {

// The child's answer on the pipe: a tag byte, then either the error text or the three arrays with sizes.
constexpr char kOk = 'M', kError = 'E';
// Time the importer gets: 5 s, plus 1 s per 4 MiB of file (a 256 MiB file, the loader's limit, gets 69 s).
constexpr unsigned kImportSecondsBase = 5;
constexpr std::size_t kImportBytesPerSecond = std::size_t{4} << 20;

bool write_all(int fd, const void* data, std::size_t size) {
  const char* p = static_cast<const char*>(data);
  while (size > 0) {
    const ssize_t n = ::write(fd, p, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    p += n;
    size -= static_cast<std::size_t>(n);
  }
  return true;
}

template <class T>
bool write_array(int fd, const std::vector<T>& v) {
  const std::uint64_t n = v.size();
  return write_all(fd, &n, sizeof n) && (n == 0 || write_all(fd, v.data(), n * sizeof(T)));
}

template <class T>
void read_array(const std::string& msg, std::size_t& at, std::vector<T>& out, const std::string& path) {
  std::uint64_t n = 0;
  if (msg.size() - at < sizeof n) fail(path, "malformed mesh: the importer's answer was cut short");
  std::memcpy(&n, msg.data() + at, sizeof n);
  at += sizeof n;
  if (n > (msg.size() - at) / sizeof(T)) fail(path, "malformed mesh: the importer's answer was cut short");
  out.resize(n);
  if (n > 0) std::memcpy(out.data(), msg.data() + at, n * sizeof(T));  // memcpy(null, ..., 0) is UB
  at += n * sizeof(T);
}

[[noreturn]] void child(int fd, const std::function<RawMesh()>& import, unsigned seconds) {
  // assimp can also loop forever on a malformed file: bounded time, then SIGALRM's default action ends it.
  std::signal(SIGALRM, SIG_DFL);
  ::alarm(seconds);
  bool ok = false;
  try {
    const RawMesh raw = import();
    ok = write_all(fd, &kOk, 1) && write_array(fd, raw.positions) && write_array(fd, raw.normals) &&
         write_array(fd, raw.triangles);
  } catch (const Error& e) {
    ok = write_all(fd, &kError, 1) && write_all(fd, e.what(), std::strlen(e.what()));
  } catch (...) {
    ok = false;
  }
  ::close(fd);
  ::_exit(ok ? 0 : 3);  // no atexit handlers, no flushing of the parent's buffers
}

}  // namespace

RawMesh import_isolated(const std::string& path, const std::function<RawMesh()>& import, std::size_t bytes) {
  int fds[2];
  if (::pipe(fds) != 0) fail(path, std::string("cannot start the mesh importer: ") + std::strerror(errno));
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    fail(path, std::string("cannot start the mesh importer: ") + std::strerror(errno));
  }
  if (pid == 0) {
    ::close(fds[0]);
    child(fds[1], import, static_cast<unsigned>(kImportSecondsBase + bytes / kImportBytesPerSecond));
  }
  ::close(fds[1]);
  std::string msg;
  char buf[1 << 16];
  for (;;) {
    const ssize_t n = ::read(fds[0], buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    msg.append(buf, static_cast<std::size_t>(n));
  }
  ::close(fds[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (WIFSIGNALED(status) && WTERMSIG(status) == SIGALRM) {
    fail(path, "malformed mesh: the importer did not finish in time on it");
  }
  if (WIFSIGNALED(status)) {
    fail(path, std::string("malformed mesh: the importer crashed on it (") + ::strsignal(WTERMSIG(status)) + ")");
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0 || msg.empty()) {
    fail(path, "malformed mesh: the importer failed on it");
  }
  if (msg[0] == kError) throw Error(msg.substr(1));
  RawMesh raw;
  std::size_t at = 1;
  read_array(msg, at, raw.positions, path);
  read_array(msg, at, raw.normals, path);
  read_array(msg, at, raw.triangles, path);
  return raw;
}

}  // namespace spanshade::raster
