#include "apps/batch/files.hpp"

#include "apps/batch/batch.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <utility>

namespace cuspidal {
namespace batch {

Fd& Fd::operator=(Fd&& o) noexcept {
  std::swap(fd_, o.fd_);
  return *this;
}

Fd::~Fd() {
  if (fd_ >= 0) ::close(fd_);
}

std::string errno_text() { return std::strerror(errno); }

bool write_all(int fd, const char* p, size_t n) {
  while (n > 0) {
    const ssize_t k = ::write(fd, p, n);
    if (k < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    p += k;
    n -= size_t(k);
  }
  return true;
}

std::string dir_of(const std::string& path) {
  const size_t slash = path.rfind('/');
  return slash == std::string::npos ? "." : (slash == 0 ? "/" : path.substr(0, slash));
}

void fsync_dir_of(const std::string& path) {
  const Fd d(::open(dir_of(path).c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC));
  if (d) ::fsync(d.get());
}

ReplacementFile::ReplacementFile(const std::string& target, const std::string& tag)
    : target_(target), tmp_(target + tag + std::to_string(::getpid())) {
  fd_ = Fd(::open(tmp_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644));
  if (!fd_) throw RunInputError(RunInput::OutputFile, "cannot create '" + tmp_ + "': " + errno_text());
}

ReplacementFile::~ReplacementFile() {
  if (!committed_) ::unlink(tmp_.c_str());
}

void ReplacementFile::append(const std::string& bytes) {
  buf_ += bytes;
  if (buf_.size() > (1u << 20)) flush();
}

void ReplacementFile::flush() {
  if (!write_all(fd_.get(), buf_.data(), buf_.size()))
    throw std::runtime_error("cannot write '" + tmp_ + "': " + errno_text());
  buf_.clear();
}

void ReplacementFile::commit(const std::function<void(const std::string&)>& before_rename) {
  flush();
  if (::fsync(fd_.get()) != 0) throw std::runtime_error("cannot write '" + tmp_ + "': " + errno_text());
  fd_ = Fd();
  if (before_rename) before_rename(tmp_);
  if (::rename(tmp_.c_str(), target_.c_str()) != 0)
    throw std::runtime_error("cannot replace '" + target_ + "': " + errno_text());
  committed_ = true;
  fsync_dir_of(target_);
}

}  // namespace batch
}  // namespace cuspidal
