// Atomic writes (temp file, fsync, rename) and whole-file reads for every output and
// input of the project.
#include "biped/io/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "biped/core/error.h"

namespace biped::io {

AtomicFileWriter::AtomicFileWriter(const std::string& path) : path_(path) {
  static std::atomic<unsigned> counter{0};
  tmp_ = path + ".tmp." + std::to_string(::getpid()) + "." + std::to_string(counter.fetch_add(1));
  fd_ = ::open(tmp_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) throw std::runtime_error(path + ": cannot write: " + std::strerror(errno));
  buffer_.reserve(kBlock + (kBlock >> 2));
}

AtomicFileWriter::~AtomicFileWriter() {
  if (fd_ >= 0) {
    ::close(fd_);
    ::unlink(tmp_.c_str());
  }
}

void AtomicFileWriter::fail(const char* what) {
  const std::string why = std::strerror(errno);
  ::close(fd_);
  ::unlink(tmp_.c_str());
  fd_ = -1;
  throw std::runtime_error(path_ + ": " + what + ": " + why);
}

void AtomicFileWriter::write(std::string_view text) {
  if (buffer_.size() + text.size() <= kBlock) {
    buffer_.append(text);
    return;
  }
  flush();
  if (text.size() < kBlock) buffer_.append(text);
  else writeAll(text.data(), text.size());  // large pieces go straight to the file
}

void AtomicFileWriter::flush() {
  writeAll(buffer_.data(), buffer_.size());
  buffer_.clear();
}

void AtomicFileWriter::writeAll(const char* data, size_t size) {
  size_t done = 0;
  while (done < size) {
    const ssize_t n = ::write(fd_, data + done, size - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      fail("write failed");
    }
    done += static_cast<size_t>(n);
  }
}

void AtomicFileWriter::commit() {
  flush();
  // fsync before the rename: after a crash of the machine the target holds either the
  // old or the new content, never a renamed empty file.
  if (::fsync(fd_) != 0) fail("flush failed");
  const int fd = fd_;
  fd_ = -1;
  if (::close(fd) != 0) {
    const std::string why = std::strerror(errno);
    ::unlink(tmp_.c_str());
    throw std::runtime_error(path_ + ": flush failed: " + why);
  }
  if (::rename(tmp_.c_str(), path_.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    ::unlink(tmp_.c_str());
    throw std::runtime_error(path_ + ": rename failed: " + why);
  }
}

void writeFileAtomic(const std::string& path, std::initializer_list<std::string_view> pieces) {
  AtomicFileWriter w(path);
  for (std::string_view piece : pieces) w.write(piece);
  w.commit();
}

void writeFileAtomic(const std::string& path, const std::string& content) {
  writeFileAtomic(path, {std::string_view(content)});
}

std::string readFile(const std::string& path) {
  int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw InputError(path + ": cannot open file");
  struct stat st {};
  if (::fstat(fd, &st) != 0 || S_ISDIR(st.st_mode)) {
    ::close(fd);
    throw InputError(path + ": cannot open file");
  }
  std::string out;
  // Regular files: one read of the known size; pipes and /proc files: until EOF.
  if (S_ISREG(st.st_mode) && st.st_size > 0) out.reserve(static_cast<size_t>(st.st_size));
  char buf[1 << 16];
  for (;;) {
    ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0) {
      if (errno == EINTR) continue;
      ::close(fd);
      throw InputError(path + ": cannot read file: " + std::strerror(errno));
    }
    if (n == 0) break;
    out.append(buf, static_cast<size_t>(n));
  }
  ::close(fd);
  return out;
}

void ensureDirectory(const std::string& dir) {
  if (dir.empty()) return;
  std::string partial;
  size_t pos = 0;
  while (pos != std::string::npos) {
    pos = dir.find('/', pos + 1);
    partial = dir.substr(0, pos);
    if (partial.empty()) continue;
    if (::mkdir(partial.c_str(), 0755) != 0 && errno != EEXIST)
      throw std::runtime_error(dir + ": cannot create directory: " + std::strerror(errno));
  }
  struct stat st {};
  if (::stat(dir.c_str(), &st) != 0 || !S_ISDIR(st.st_mode))
    throw std::runtime_error(dir + ": not a directory");
}

std::string joinPath(const std::string& dir, const std::string& name) {
  if (dir.empty()) return name;
  if (dir.back() == '/') return dir + name;
  return dir + "/" + name;
}

}  // namespace biped::io
