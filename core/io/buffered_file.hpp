// A result file written through one buffer of its own (stdio's buffering off): the writers of
// tables (io/csv_writer.hpp, io/npy.hpp) format straight into it without allocating. Every write
// failure (disk full, not writable) throws write_failed(file) (io/text.hpp). Owns its FILE*.
#pragma once

#include <cstddef>
#include <cstdio>
#include <filesystem>
#include <vector>

namespace trackdyn::io {

class BufferedFile {
 public:
  /// Opens `file` for writing (binary); throws std::runtime_error "cannot write FILE: <reason>".
  explicit BufferedFile(const std::filesystem::path& file);
  /// Writes what is pending and closes, without throwing (after a failure: call close() first).
  ~BufferedFile();
  BufferedFile(const BufferedFile&) = delete;
  BufferedFile& operator=(const BufferedFile&) = delete;

  /// Room for at least `bytes` bytes at the end of the buffer (growing it if one piece is larger);
  /// say how many were used with commit().
  [[nodiscard]] char* reserve(std::size_t bytes);
  void commit(std::size_t bytes) { used_ += bytes; }
  void write(const void* data, std::size_t bytes);
  /// Writes what is pending, then `bytes` from `data` at the start of the file (a header whose
  /// length does not change), and closes.
  void close_rewriting_start(const void* data, std::size_t bytes);
  /// Writes what is pending and closes; throws if anything failed. Idempotent.
  void close();
  [[nodiscard]] bool is_open() const { return out_ != nullptr; }
  [[nodiscard]] const std::filesystem::path& path() const { return file_; }

 private:
  void check(bool ok) const;
  void flush();
  std::filesystem::path file_;
  std::FILE* out_ = nullptr;
  std::vector<char> buffer_;
  std::size_t used_ = 0;
};

}  // namespace trackdyn::io
