#include "util/line_reader.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>

#include "precon/util/error.hpp"

namespace precon::detail {
namespace {

constexpr std::size_t kLineChunk = std::size_t{1} << 16;

// A temporary file in $TMPDIR (or /tmp), removed from the folder at once:
// nothing is left behind however the program ends.
int make_spool() {
  std::string path =
      (std::filesystem::temp_directory_path() / "precon-check-XXXXXX").string();
  int fd = ::mkstemp(path.data());
  if (fd < 0) throw SystemError(path, "cannot create a temporary file", errno);
  ::unlink(path.c_str());
  return fd;
}

}  // namespace

LineReader::LineReader(int fd, std::string name, std::uint64_t limit, int copy_to)
    : fd_(fd), name_(std::move(name)), limit_(limit), copy_to_(copy_to) {}

bool LineReader::next(std::string_view& line) {
  for (;;) {
    if (number_ == 0 && !skip_byte_order_mark()) {
      fill();
      continue;
    }
    // Past what an earlier call scanned: a long line is scanned once.
    std::size_t from = std::max(begin_, scanned_);
    const char* base = buffer_.data();
    const void* newline = std::memchr(base + from, '\n', end_ - from);
    std::size_t until =
        newline != nullptr
            ? static_cast<std::size_t>(static_cast<const char*>(newline) - base)
            : end_;
    if (const void* cr = std::memchr(base + from, '\r', until - from)) {
      auto end = static_cast<std::size_t>(static_cast<const char*>(cr) - base);
      if (end + 1 < end_ || eof_) {
        if (end + 1 == end_ || base[end + 1] != '\n') return give(line, end);
      } else {
        fill();  // is it "\r\n"? the next byte says
        continue;
      }
    }
    if (newline != nullptr) return give(line, until);
    scanned_ = end_;
    if (eof_) {
      if (begin_ >= end_) return false;
      line = std::string_view(base + begin_, end_ - begin_);  // the last, without '\n'
      begin_ = end_;
      ++number_;
      return true;
    }
    fill();
  }
}

// The line [begin_, end), ended by the byte at `end`.
bool LineReader::give(std::string_view& line, std::size_t end) {
  line = std::string_view(buffer_.data() + begin_, end - begin_);
  begin_ = end + 1;
  ++number_;
  return true;
}

// False while too few bytes are read to tell whether the input starts with
// a byte-order mark.
bool LineReader::skip_byte_order_mark() {
  if (bom_checked_) return true;
  if (end_ - begin_ < 3 && !eof_) return false;
  bom_checked_ = true;
  if (end_ - begin_ >= 3 && std::memcmp(buffer_.data() + begin_, "\xEF\xBB\xBF", 3) == 0)
    begin_ += 3;
  return true;
}

// Reads the next chunk after the unfinished line, which moves to the front.
// The buffer holds [0, end_) and at least kLineSlack bytes more.
void LineReader::fill() {
  std::size_t keep = end_ - begin_;
  if (keep != 0 && begin_ != 0)
    std::memmove(buffer_.data(), buffer_.data() + begin_, keep);
  scanned_ -= std::min(scanned_, begin_);
  begin_ = 0;
  end_ = keep;
  if (buffer_.size() < end_ + kLineChunk + kLineSlack)
    buffer_.resize(end_ + kLineChunk + kLineSlack);
  ssize_t n = 0;
  do {
    n = ::read(fd_, buffer_.data() + end_, kLineChunk);
  } while (n < 0 && errno == EINTR);
  if (n < 0) throw SystemError(name_, "cannot read file", errno);
  if (n == 0) {
    eof_ = true;
    return;
  }
  // Endless input (`yes | precon check M --file -`) ends here, not when
  // memory or the spool's disk is full.
  total_ += static_cast<std::uint64_t>(n);
  if (total_ > limit_) throw_input_too_large(name_);
  if (copy_to_ >= 0) {
    std::string_view read(buffer_.data() + end_, static_cast<std::size_t>(n));
    if (int error = write_all(copy_to_, read); error != 0)
      throw SystemError(name_, "cannot copy to a temporary file", error);
  }
  end_ += static_cast<std::size_t>(n);
}

RereadableInput::RereadableInput(const std::string& path, std::uint64_t limit,
                                 const std::function<void(LineReader&)>& first_pass)
    : name_(path == "-" ? "<stdin>" : path),
      limit_(limit),
      fd_(path == "-" ? FileDescriptor(STDIN_FILENO, /*owned=*/false)
                      : FileDescriptor(::open(path.c_str(), O_RDONLY | O_CLOEXEC))) {
  if (fd_.get() < 0) throw SystemError(path, "cannot open file", errno);
  struct stat info {};
  if (::fstat(fd_.get(), &info) != 0) throw SystemError(name_, "cannot read file", errno);
  if (S_ISDIR(info.st_mode))
    throw InputError("is a directory; expected a file", Location{name_, 0, 0});
  if (S_ISREG(info.st_mode)) {
    LineReader lines(fd_.get(), name_, limit_);
    first_pass(lines);
    if (::lseek(fd_.get(), 0, SEEK_SET) != 0)
      throw SystemError(name_, "cannot read file", errno);
    return;
  }
  spool_ = std::make_unique<FileDescriptor>(make_spool());
  LineReader lines(fd_.get(), name_, limit_, spool_->get());
  first_pass(lines);
  if (::lseek(spool_->get(), 0, SEEK_SET) != 0)
    throw SystemError(name_, "cannot read the temporary copy", errno);
}

LineReader RereadableInput::lines() const {
  return LineReader(spool_ ? spool_->get() : fd_.get(), name_, limit_);
}

}  // namespace precon::detail
