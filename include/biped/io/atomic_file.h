#pragma once
// Output files are written whole or not at all: content goes to a temporary file in
// the same directory, is flushed, then renamed over the target. A run killed at any
// moment leaves either the previous complete file or the new complete one.
#include <initializer_list>
#include <string>
#include <string_view>

namespace biped::io {

// Writes `content` to `path` atomically. Throws std::runtime_error naming the path.
void writeFileAtomic(const std::string& path, const std::string& content);
// The same for content given in pieces (written one after the other, not joined).
void writeFileAtomic(const std::string& path, std::initializer_list<std::string_view> pieces);

// The same written as it comes: text is buffered and written to the temporary file in
// large blocks; commit() flushes, syncs and renames. Destroyed without commit() (an
// exception on the way), it removes the temporary file and the target is untouched.
class AtomicFileWriter {
 public:
  explicit AtomicFileWriter(const std::string& path);
  ~AtomicFileWriter();
  AtomicFileWriter(const AtomicFileWriter&) = delete;
  AtomicFileWriter& operator=(const AtomicFileWriter&) = delete;

  void write(std::string_view text);
  // Buffer to append to directly (flushed when it grows past the block size).
  std::string& buffer() { return buffer_; }
  void flushIfFull() {
    if (buffer_.size() >= kBlock) flush();
  }
  void commit();

 private:
  static constexpr size_t kBlock = 1 << 20;
  void flush();
  void writeAll(const char* data, size_t size);
  [[noreturn]] void fail(const char* what);
  std::string path_, tmp_;
  int fd_ = -1;
  std::string buffer_;
};

// Reads a whole file. Throws InputError naming the path if it cannot be read.
std::string readFile(const std::string& path);

// Creates `dir` and its parents if missing. Throws naming the directory.
void ensureDirectory(const std::string& dir);

// "dir/name" (no doubled slash).
std::string joinPath(const std::string& dir, const std::string& name);

}  // namespace biped::io
