#include "io/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "calib/error.h"

namespace gyrocal {

AtomicOutput::AtomicOutput(std::string path) : path_(std::move(path)) {
  const auto slash = path_.rfind('/');
  const std::string dir = slash == std::string::npos ? "." : path_.substr(0, slash);
  const std::string base = slash == std::string::npos ? path_ : path_.substr(slash + 1);
  std::vector<char> templ(dir.size() + base.size() + 32);
  std::snprintf(templ.data(), templ.size(), "%s/.%s.tmp.XXXXXX", dir.c_str(), base.c_str());
  const int fd = mkstemp(templ.data());
  if (fd < 0) throw Error(path_, 0, std::string("cannot create output: ") + std::strerror(errno));
  tmp_path_ = templ.data();
  const mode_t mask = ::umask(0);  // mkstemp makes 0600; give the usual 0666 & ~umask
  ::umask(mask);
  ::fchmod(fd, 0666 & ~mask);
  file_ = fdopen(fd, "wb");
  if (!file_) {
    const int err = errno;
    ::close(fd);
    ::unlink(tmp_path_.c_str());
    throw Error(path_, 0, std::string("cannot create output: ") + std::strerror(err));
  }
  std::setvbuf(file_, nullptr, _IOFBF, 1 << 20);
}

AtomicOutput::~AtomicOutput() {
  if (file_) std::fclose(file_);
  if (!committed_ && !tmp_path_.empty()) ::unlink(tmp_path_.c_str());
}

void AtomicOutput::Fail(const std::string& what) {
  const int err = errno;
  if (file_) std::fclose(file_);
  file_ = nullptr;
  ::unlink(tmp_path_.c_str());
  tmp_path_.clear();
  throw Error(path_, 0, what + ": " + std::strerror(err) + "; nothing written");
}

void AtomicOutput::Write(std::string_view bytes) {
  if (!file_) throw Error(path_, 0, "output already closed");
  if (bytes.empty()) return;
  if (std::fwrite(bytes.data(), 1, bytes.size(), file_) != bytes.size()) Fail("cannot write output");
  written_ += static_cast<int64_t>(bytes.size());
  if (written_ - writeback_from_ >= kWritebackBytes) StartWriteback();
}

// Starts the disk writes of what is written so far, without waiting for
// them: a long output then reaches the disk while the rest is being made,
// and Commit's fsync has only the tail left (on a 480 MB import it waited
// 0.3 s). Linux only; elsewhere the fsync does it all.
void AtomicOutput::StartWriteback() {
#if defined(__linux__)
  if (std::fflush(file_) != 0) Fail("cannot write output");
  ::sync_file_range(fileno(file_), writeback_from_, written_ - writeback_from_, SYNC_FILE_RANGE_WRITE);
#endif
  writeback_from_ = written_;
}

void AtomicOutput::Commit() {
  if (!file_) throw Error(path_, 0, "output already closed");
  if (std::fflush(file_) != 0) Fail("cannot write output");
  if (::fsync(fileno(file_)) != 0) Fail("cannot write output");
  if (std::fclose(file_) != 0) {
    file_ = nullptr;
    Fail("cannot write output");
  }
  file_ = nullptr;
  if (std::rename(tmp_path_.c_str(), path_.c_str()) != 0) Fail("cannot rename output into place");
  committed_ = true;
}

void WriteFileAtomic(const std::string& path, std::string_view content) {
  AtomicOutput out(path);
  out.Write(content);
  out.Commit();
}

}  // namespace gyrocal
