#include "io/buffered_file.hpp"

#include "io/text.hpp"

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace trackdyn::io {

BufferedFile::BufferedFile(const std::filesystem::path& file) : file_(file), buffer_(std::size_t{1} << 16) {
  out_ = std::fopen(file.c_str(), "wb");
  if (out_ == nullptr)
    throw std::runtime_error("cannot write " + file.string() + ": " + std::strerror(errno));
  std::setvbuf(out_, nullptr, _IONBF, 0);
}

BufferedFile::~BufferedFile() {
  if (out_ == nullptr) return;
  if (used_ > 0) (void)std::fwrite(buffer_.data(), 1, used_, out_);
  std::fclose(out_);
}

void BufferedFile::check(bool ok) const {
  if (!ok || std::ferror(out_)) throw write_failed(file_);
}

void BufferedFile::flush() {
  if (used_ == 0) return;
  check(std::fwrite(buffer_.data(), 1, used_, out_) == used_);
  used_ = 0;
}

char* BufferedFile::reserve(std::size_t bytes) {
  if (used_ + bytes > buffer_.size()) {
    flush();
    if (bytes > buffer_.size()) buffer_.resize(bytes);
  }
  return buffer_.data() + used_;
}

void BufferedFile::write(const void* data, std::size_t bytes) {
  std::memcpy(reserve(bytes), data, bytes);
  commit(bytes);
}

void BufferedFile::close_rewriting_start(const void* data, std::size_t bytes) {
  if (out_ == nullptr) return;
  flush();
  check(std::fseek(out_, 0, SEEK_SET) == 0);
  check(std::fwrite(data, 1, bytes, out_) == bytes);
  close();
}

void BufferedFile::close() {
  if (out_ == nullptr) return;
  flush();
  const int rc = std::fclose(out_);
  out_ = nullptr;
  if (rc != 0) throw std::runtime_error("closing " + file_.string() + " failed: " + std::strerror(errno));
}

}  // namespace trackdyn::io
