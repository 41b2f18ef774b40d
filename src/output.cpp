// Atomic outputs: temporary file, fsync, rename (output.hpp).
#include "tpdm/output.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <mutex>

#include "tpdm/error.hpp"

namespace tpdm {

namespace {

// The temporaries of writes in progress, for remove_partial_outputs(): fixed
// slots of fixed size, so that a signal handler can walk them.
constexpr int kSlots = 32;
constexpr std::size_t kPathMax = 4096;
struct Slot {
  std::atomic<int> state{0};  // 0 free, 1 being filled, 2 holds a path
  char path[kPathMax];
};
Slot slots[kSlots];

int claim(const std::string& path) {
  if (path.size() >= kPathMax) return -1;
  for (int i = 0; i < kSlots; ++i) {
    int expected = 0;
    if (slots[i].state.compare_exchange_strong(expected, 1)) {
      std::memcpy(slots[i].path, path.c_str(), path.size() + 1);
      slots[i].state.store(2);
      return i;
    }
  }
  return -1;  // more than kSlots at once: still atomic, only not cleaned on a signal
}

void release(int slot) {
  if (slot >= 0) slots[slot].state.store(0);
}

[[noreturn]] void fail(const std::string& path, const char* what, int error) {
  throw Error(ErrorCode::output, path + ": " + what + ": " + std::strerror(error));
}

mode_t new_file_mode() {
  static const mode_t mode = [] {
    static std::mutex m;
    std::lock_guard<std::mutex> lock(m);
    const mode_t mask = ::umask(022);
    ::umask(mask);
    return static_cast<mode_t>(0666 & ~mask);
  }();
  return mode;
}

bool write_all(int fd, std::string_view bytes) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, std::min<std::size_t>(bytes.size() - done, 1 << 30));
    if (n < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    done += static_cast<std::size_t>(n);
  }
  return true;
}

// The file a write to `path` replaces: the target of a link, else path itself.
std::string resolved(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_symlink(path, ec)) return path;
  const std::filesystem::path target = std::filesystem::weakly_canonical(path, ec);
  return ec ? path : target.string();
}

}  // namespace

void write_file_atomic(const std::string& path_in, std::string_view bytes) {
  if (path_in == "-") {
    std::fflush(stdout);
    if (!write_all(STDOUT_FILENO, bytes)) fail("standard output", "write failed", errno);
    return;
  }
  const std::string path = resolved(path_in);
  const std::filesystem::path target(path);
  const std::filesystem::path folder = target.has_parent_path() ? target.parent_path() : std::filesystem::path(".");
  struct stat existing {};
  const bool replaces = ::stat(path.c_str(), &existing) == 0;
  if (replaces && S_ISDIR(existing.st_mode)) throw Error(ErrorCode::output, path_in + ": is a directory");
  // The temporary is registered before it is made, so that a signal at any
  // point finds it (unlinking a name not made yet is harmless).
  static std::atomic<unsigned> counter{0};
  std::string temp;
  int fd = -1, slot = -1;
  for (int attempt = 0; fd < 0; ++attempt) {
    temp = (folder / ("." + target.filename().string() + ".tpdm-" + std::to_string(::getpid()) + "-" +
                      std::to_string(counter++)))
               .string();
    slot = claim(temp);
    fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
    if (fd < 0) {
      const int error = errno;
      release(slot);
      if (error != EEXIST || attempt > 100) fail(path_in, "cannot write", error);
    }
  }
  auto abandon = [&](const char* what, int error) {
    ::close(fd);
    ::unlink(temp.c_str());
    release(slot);
    fail(path_in, what, error);
  };
  if (!write_all(fd, bytes)) abandon("write failed", errno);
  if (::fchmod(fd, replaces ? existing.st_mode & 07777 : new_file_mode()) != 0) abandon("cannot set permissions", errno);
  if (::fsync(fd) != 0 && errno != EINVAL && errno != EROFS) abandon("write failed", errno);
  if (::close(fd) != 0) {
    const int error = errno;
    ::unlink(temp.c_str());
    release(slot);
    fail(path_in, "write failed", error);
  }
  if (::rename(temp.c_str(), path.c_str()) != 0) {
    const int error = errno;
    ::unlink(temp.c_str());
    release(slot);
    fail(path_in, "cannot replace the file", error);
  }
  release(slot);
}

void remove_partial_outputs() noexcept {
  for (Slot& s : slots)
    if (s.state.load() == 2) ::unlink(s.path);
}

bool same_file(const std::string& a, const std::string& b) {
  if (a == "-" || b == "-") return false;
  struct stat sa {}, sb {};
  if (::stat(a.c_str(), &sa) != 0 || ::stat(b.c_str(), &sb) != 0) return false;
  return sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
}

}  // namespace tpdm
