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

// Writes a whole file atomically: text to file.tmp, then a rename over file, so a
// reader (or a killed run) sees the old file or the new one, never half of one; with
// durable, an fsync before the rename (the new file survives a crash of the machine).
// Throws a KernelError naming the file on any failure (the temporary removed).
void write_file_atomically(const std::filesystem::path& file, std::string_view text,
                           bool durable = false);

}  // namespace alula::kernel
