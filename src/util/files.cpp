#include "precon/util/files.hpp"

#include <fcntl.h>
#include <sys/random.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <streambuf>

#include "precon/util/error.hpp"
#include "precon/util/hash.hpp"
#include "util/huge_pages.hpp"

namespace precon {
namespace {

// Reads what `fd` holds into `out`: first the `expected` bytes that a
// regular file's size promises, into room already there, then whatever else
// comes (a file that grew, a pipe) in chunks. false with errno set on error.
bool read_all(int fd, std::string& out, std::size_t expected) {
  out.resize(expected);
  std::size_t have = 0;
  while (have < expected) {
    ssize_t n = ::read(fd, out.data() + have, expected - have);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) return false;
    if (n == 0) break;
    have += static_cast<std::size_t>(n);
  }
  out.resize(have);
  char chunk[1 << 16];
  for (;;) {
    ssize_t n = ::read(fd, chunk, sizeof chunk);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) return false;
    if (n == 0) return true;
    out.append(chunk, static_cast<std::size_t>(n));
  }
}

// A stream buffer over a descriptor that remembers the first error's errno.
class DescriptorBuffer : public std::streambuf {
 public:
  explicit DescriptorBuffer(int fd) : fd_(fd) { setp(buffer_, buffer_ + sizeof buffer_); }
  [[nodiscard]] int error() const { return error_; }

 protected:
  int_type overflow(int_type c) override {
    if (drain() != 0) return traits_type::eof();
    if (c != traits_type::eof()) {
      *pptr() = static_cast<char>(c);
      pbump(1);
    }
    return traits_type::not_eof(c);
  }
  int sync() override { return drain() == 0 ? 0 : -1; }

 private:
  int drain() {
    if (error_ == 0)
      error_ = write_all(
          fd_, std::string_view(pbase(), static_cast<std::size_t>(pptr() - pbase())));
    setp(buffer_, buffer_ + sizeof buffer_);
    return error_;
  }

  int fd_;
  int error_ = 0;
  char buffer_[1 << 16];
};

// A new file beside `path` that nobody else can have opened: an
// unpredictable name, created exclusively, never through a symbolic link.
FileDescriptor create_temporary(const std::string& path, std::string& temp) {
  for (int attempt = 0; attempt < 100; ++attempt) {
    std::uint64_t bits = 0;
    if (getrandom(&bits, sizeof bits, 0) != static_cast<ssize_t>(sizeof bits)) {
      bits = mix64(static_cast<std::uint64_t>(::getpid()) ^
                   (static_cast<std::uint64_t>(attempt) << 32) ^
                   reinterpret_cast<std::uintptr_t>(&bits));
    }
    char suffix[17];
    std::snprintf(suffix, sizeof suffix, "%016llx",
                  static_cast<unsigned long long>(bits));
    temp = path + ".tmp." + suffix;
    int fd =
        ::open(temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
    if (fd >= 0) return FileDescriptor(fd);
    if (errno != EEXIST) throw SystemError(path, "cannot create a temporary file", errno);
  }
  throw SystemError(path, "cannot create a temporary file", EEXIST);
}

// Writes through `write_into(fd)` (which returns 0 or an errno) into a
// temporary file, then renames it over `path`. On any failure, an exception
// from `write_into` included, the temporary file is removed.
template <typename WriteInto>
void replace_file(const std::string& path, WriteInto write_into) {
  std::string temp;
  FileDescriptor fd = create_temporary(path, temp);
  try {
    if (int error = write_into(fd.get()); error != 0) {
      throw SystemError(path, "cannot write file", error);
    }
    if (int error = fd.close(); error != 0) {
      throw SystemError(path, "cannot write file", error);
    }
    if (std::rename(temp.c_str(), path.c_str()) != 0) {
      throw SystemError(path, "cannot replace the file", errno);
    }
  } catch (...) {
    ::unlink(temp.c_str());
    throw;
  }
}

}  // namespace

FileDescriptor::~FileDescriptor() {
  if (owned_ && fd_ >= 0) ::close(fd_);
}

int FileDescriptor::close() {
  int fd = fd_;
  fd_ = -1;
  if (!owned_ || fd < 0) return 0;
  return ::close(fd) == 0 ? 0 : errno;
}

int write_all(int fd, std::string_view data) {
  while (!data.empty()) {
    ssize_t n = ::write(fd, data.data(), data.size());
    if (n < 0) {
      if (errno == EINTR) continue;
      return errno;
    }
    data.remove_prefix(static_cast<std::size_t>(n));
  }
  return 0;
}

std::string read_file(const std::string& path) {
  if (path == "-") {
    std::ostringstream buffer;
    buffer << std::cin.rdbuf();
    if (std::cin.bad()) throw SystemError("<stdin>", "cannot read", EIO);
    return buffer.str();
  }
  FileDescriptor fd(::open(path.c_str(), O_RDONLY | O_CLOEXEC));
  if (fd.get() < 0) throw SystemError(path, "cannot open file", errno);
  struct stat info {};
  if (::fstat(fd.get(), &info) != 0) throw SystemError(path, "cannot read file", errno);
  if (S_ISDIR(info.st_mode)) {
    throw InputError("is a directory; expected a file", Location{path, 0, 0});
  }
  // Sized up front: growing the string would hold two copies of a large log.
  // Files whose size is unknown up front (pipes, /proc) are read to the end.
  std::size_t expected = S_ISREG(info.st_mode) && info.st_size > 0
                             ? static_cast<std::size_t>(info.st_size)
                             : 0;
  std::string content;
  detail::reserve_on_huge_pages(content, expected);
  if (!read_all(fd.get(), content, expected))
    throw SystemError(path, "cannot read file", errno);
  return content;
}

void write_file_atomically(const std::string& path, std::string_view content) {
  replace_file(path, [&](int fd) { return write_all(fd, content); });
}

void write_file_atomically(const std::string& path,
                           const std::function<void(std::ostream&)>& write) {
  replace_file(path, [&](int fd) {
    DescriptorBuffer buffer(fd);
    std::ostream out(&buffer);
    write(out);
    out.flush();
    if (buffer.error() != 0) return buffer.error();
    return out ? 0 : EIO;
  });
}

}  // namespace precon
