// A text file written in whole rows, each handed to the operating system as soon as it
// is complete (one write(2) per row), so that a killed run leaves only whole rows and a
// reader sees every row the run had computed. A failed write (a full disk, a device
// error) truncates the file back to its last whole row and throws a KernelError naming
// the file and the system's reason; nothing is lost silently.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string_view>

namespace alula::kernel {

class RowFile {
 public:
  enum class Mode { truncate, append };
  RowFile(const std::filesystem::path& file, Mode mode);
  RowFile(const RowFile&) = delete;
  RowFile& operator=(const RowFile&) = delete;
  ~RowFile();

  // Writes text (one or more whole rows, each ending in '\n') with one write(2) (or
  // several, if the system takes part of it); throws on failure, the file cut back to
  // what it held before the call.
  void write(std::string_view text);
  // fsync(2): the rows written so far survive a crash of the machine (checkpoints).
  void sync();
  // Bytes the file holds (its rows so far).
  std::uint64_t size() const { return size_; }
  const std::filesystem::path& path() const { return file_; }

 private:
  std::filesystem::path file_;
  int fd_ = -1;
  std::uint64_t size_ = 0;
};

// A whole file written atomically: its parts go to file.tmp, commit() renames it over
// file, so a reader (or a killed run) sees the old file or the new one, never half of
// one. With durable, an fsync before the rename (the new file survives a crash of the
// machine). A failure throws a KernelError naming the file and the system's reason; a
// file destroyed without commit() removes its temporary.
class AtomicFile {
 public:
  explicit AtomicFile(const std::filesystem::path& file, bool durable = false);
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  ~AtomicFile();
  // Appends bytes (write(2), no copy of large arrays); the first failure is kept and
  // reported by commit().
  void write(const void* data, std::size_t n);
  void write(std::string_view text) { write(text.data(), text.size()); }
  void commit();

 private:
  std::filesystem::path file_, tmp_;
  bool durable_;
  int fd_ = -1;
  int err_ = 0;
};

// An AtomicFile of one piece.
void write_file_atomically(const std::filesystem::path& file, std::string_view text,
                           bool durable = false);

}  // namespace alula::kernel
