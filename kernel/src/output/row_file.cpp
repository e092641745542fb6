#include "alula/kernel/row_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>

#include "alula/kernel/error.hpp"

namespace fs = std::filesystem;

namespace alula::kernel {
namespace {

[[noreturn]] void fail(const fs::path& file, int err) {
  throw KernelError("cannot write " + file.string() + ": " + std::strerror(err));
}

// write(2) until every byte is taken, retrying after a signal; the errno of a failure.
int write_all(int fd, std::string_view text) {
  const char* p = text.data();
  std::size_t left = text.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      return errno;
    }
    if (n == 0) return EIO;
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  return 0;
}

}  // namespace

RowFile::RowFile(const fs::path& file, Mode mode) : file_(file) {
  const int flags =
      O_WRONLY | O_CREAT | O_CLOEXEC | (mode == Mode::append ? O_APPEND : O_TRUNC);
  fd_ = ::open(file.c_str(), flags, 0644);
  if (fd_ < 0) fail(file_, errno);
  struct stat st {};
  if (mode == Mode::append && ::fstat(fd_, &st) == 0 && S_ISREG(st.st_mode))
    size_ = static_cast<std::uint64_t>(st.st_size);
}

RowFile::~RowFile() {
  if (fd_ >= 0) ::close(fd_);
}

void RowFile::write(std::string_view text) {
  const int err = write_all(fd_, text);
  if (err != 0) {
    // Part of the text may have reached the file: cut it back to whole rows (on a
    // device that cannot be truncated, such as /dev/full, there is nothing to cut).
    struct stat st {};
    if (::fstat(fd_, &st) == 0 && S_ISREG(st.st_mode))
      (void)!::ftruncate(fd_, static_cast<off_t>(size_));
    fail(file_, err);
  }
  size_ += text.size();
}

void RowFile::sync() {
  if (::fsync(fd_) != 0 && errno != EINVAL && errno != EROFS) fail(file_, errno);
}

AtomicFile::AtomicFile(const fs::path& file, bool durable)
    : file_(file), tmp_(fs::path(file) += ".tmp"), durable_(durable) {
  fd_ = ::open(tmp_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) fail(tmp_, errno);
}

AtomicFile::~AtomicFile() {
  if (fd_ >= 0) {
    ::close(fd_);
    ::unlink(tmp_.c_str());
  }
}

void AtomicFile::write(const void* data, std::size_t n) {
  if (err_ == 0)
    err_ = write_all(fd_, std::string_view(static_cast<const char*>(data), n));
}

void AtomicFile::commit() {
  int err = err_;
  if (err == 0 && durable_ && ::fsync(fd_) != 0 && errno != EINVAL && errno != EROFS)
    err = errno;
  if (::close(fd_) != 0 && err == 0) err = errno;
  fd_ = -1;
  if (err == 0 && ::rename(tmp_.c_str(), file_.c_str()) != 0) err = errno;
  if (err != 0) {
    ::unlink(tmp_.c_str());
    fail(file_, err);
  }
}

void write_file_atomically(const fs::path& file, std::string_view text, bool durable) {
  AtomicFile f(file, durable);
  f.write(text);
  f.commit();
}

}  // namespace alula::kernel
