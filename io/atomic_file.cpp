#include "io/atomic_file.h"

#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <set>

#include "calib/error.h"

namespace gyrocal {
namespace {

// The temporaries a signal handler removes. Plain arrays and lock-free
// atomics: a handler may touch nothing else. 0 free, 1 being filled, 2 live.
constexpr int kSlots = 64;
constexpr size_t kPathMax = 4096;
char g_tmp_paths[kSlots][kPathMax];
std::atomic<int> g_slot_state[kSlots];

int RegisterTemporary(const std::string& path) {
  if (path.size() >= kPathMax) return -1;
  for (int k = 0; k < kSlots; ++k) {
    int free_state = 0;
    if (!g_slot_state[k].compare_exchange_strong(free_state, 1)) continue;
    std::memcpy(g_tmp_paths[k], path.c_str(), path.size() + 1);
    g_slot_state[k].store(2);
    return k;
  }
  return -1;  // more than kSlots outputs at once: this one is not swept on a signal
}

void ReleaseTemporary(int slot) {
  if (slot >= 0) g_slot_state[slot].store(0);
}

extern "C" void RemoveTemporariesAndDie(int sig) {
  for (int k = 0; k < kSlots; ++k)
    if (g_slot_state[k].load() == 2) ::unlink(g_tmp_paths[k]);
  ::signal(sig, SIG_DFL);
  ::raise(sig);
}

std::string FolderOf(const std::string& path) {
  const auto slash = path.rfind('/');
  if (slash == std::string::npos) return ".";
  return slash == 0 ? "/" : path.substr(0, slash);
}

std::string BaseOf(const std::string& path) {
  const auto slash = path.rfind('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

// The pid in ".NAME.gyrocal-PID.XXXXXX", or 0 when the name is not one of ours.
pid_t TemporaryOwner(const std::string& name) {
  if (name.size() < 2 || name[0] != '.') return 0;
  const auto tag = name.rfind(".gyrocal-");
  if (tag == std::string::npos) return 0;
  const auto dot = name.find('.', tag + 9);
  if (dot == std::string::npos || name.size() - dot != 7) return 0;
  pid_t pid = 0;
  for (size_t k = tag + 9; k < dot; ++k) {
    if (name[k] < '0' || name[k] > '9') return 0;
    pid = pid * 10 + (name[k] - '0');
  }
  return pid;
}

// Removes the temporaries a killed run left in this folder (their process is
// gone), once per folder and process.
void SweepStaleTemporaries(const std::string& dir) {
  static std::mutex mutex;
  static std::set<std::string> swept;
  {
    std::lock_guard<std::mutex> lock(mutex);
    if (!swept.insert(dir).second) return;
  }
  DIR* d = ::opendir(dir.c_str());
  if (!d) return;
  while (const dirent* e = ::readdir(d)) {
    const pid_t owner = TemporaryOwner(e->d_name);
    if (owner <= 0 || owner == ::getpid()) continue;
    if (::kill(owner, 0) == 0 || errno != ESRCH) continue;  // alive, or not ours to judge
    ::unlinkat(::dirfd(d), e->d_name, 0);
  }
  ::closedir(d);
}

std::string TemporaryFolder() {
  const char* t = std::getenv("TMPDIR");
  return t && *t ? t : "/tmp";
}

}  // namespace

namespace {
thread_local OutputTransaction* g_open_transaction = nullptr;

// Puts one finished output in place: a device or FIFO written through, a
// regular file renamed over. Throws Error (the temporary is removed).
void PlaceOutput(const OutputTransaction::Staged& s);
}  // namespace

// A name that stands for an open file of this process (/dev/stdout,
// /dev/fd/1, /proc/self/fd/1): written through, whatever it points at.
bool NamesAnOpenFile(const std::string& path) {
  for (const char* prefix : {"/dev/stdout", "/dev/stderr", "/dev/fd/", "/proc/self/fd/"})
    if (path.rfind(prefix, 0) == 0) return true;
  return false;
}

AtomicOutput::AtomicOutput(std::string path) : path_(std::move(path)), target_(path_) {
  if (path_.empty()) throw Error("an output path is empty");
  struct stat st;
  if (::stat(path_.c_str(), &st) == 0) {
    if (S_ISDIR(st.st_mode)) throw Error(path_, 0, "is a folder, not a file: give a file name; nothing written");
    through_ = !S_ISREG(st.st_mode) || NamesAnOpenFile(path_);  // a device, FIFO or stdout: never renamed over
    struct stat link;
    // A symbolic link to a regular file: the file it points at is replaced,
    // the link kept.
    if (!through_ && ::lstat(path_.c_str(), &link) == 0 && S_ISLNK(link.st_mode)) {
      std::error_code ec;
      const auto resolved = std::filesystem::canonical(path_, ec);
      if (ec) throw Error(path_, 0, "cannot follow the link: " + ec.message() + "; nothing written");
      target_ = resolved.string();
    }
  }
  const std::string dir = through_ ? TemporaryFolder() : FolderOf(target_);
  SweepStaleTemporaries(dir);
  const std::string templ_text =
      dir + "/." + (through_ ? std::string("output") : BaseOf(target_)) + ".gyrocal-" + std::to_string(::getpid()) + ".XXXXXX";
  std::vector<char> templ(templ_text.begin(), templ_text.end());
  templ.push_back('\0');
  const int fd = mkstemp(templ.data());
  if (fd < 0) throw Error(path_, 0, std::string("cannot create output: ") + std::strerror(errno));
  tmp_path_ = templ.data();
  slot_ = RegisterTemporary(tmp_path_);
  const mode_t mask = ::umask(0);  // mkstemp makes 0600; give the usual 0666 & ~umask
  ::umask(mask);
  ::fchmod(fd, 0666 & ~mask);
  file_ = fdopen(fd, "wb");
  if (!file_) {
    const int err = errno;
    ::close(fd);
    ::unlink(tmp_path_.c_str());
    ReleaseTemporary(slot_);
    throw Error(path_, 0, std::string("cannot create output: ") + std::strerror(err));
  }
  std::setvbuf(file_, nullptr, _IOFBF, 1 << 20);
}

AtomicOutput::~AtomicOutput() {
  if (file_) std::fclose(file_);
  if (!committed_ && !tmp_path_.empty()) ::unlink(tmp_path_.c_str());
  ReleaseTemporary(slot_);
}

void AtomicOutput::Fail(const std::string& what) {
  const int err = errno;
  if (file_) std::fclose(file_);
  file_ = nullptr;
  ::unlink(tmp_path_.c_str());
  tmp_path_.clear();
  ReleaseTemporary(slot_);
  slot_ = -1;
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

void AtomicOutput::Finish() {
  if (finished_) return;
  if (!file_) throw Error(path_, 0, "output already closed");
  if (std::fflush(file_) != 0) Fail("cannot write output");
  if (!through_ && ::fsync(fileno(file_)) != 0) Fail("cannot write output");
  if (std::fclose(file_) != 0) {
    file_ = nullptr;
    Fail("cannot write output");
  }
  file_ = nullptr;
  finished_ = true;
}

void AtomicOutput::Commit() {
  Finish();
  OutputTransaction::Staged staged{tmp_path_, target_, through_, slot_, path_};
  committed_ = true;  // the temporary is the transaction's, or in place, from here
  slot_ = -1;
  if (OutputTransaction* tx = OutputTransaction::Open()) {
    tx->Stage(std::move(staged));
    return;
  }
  PlaceOutput(staged);
}

OutputTransaction::OutputTransaction() {
  if (g_open_transaction) throw Error("an output transaction is already open");
  g_open_transaction = this;
}

OutputTransaction::~OutputTransaction() {
  Discard();
  if (g_open_transaction == this) g_open_transaction = nullptr;
}

OutputTransaction* OutputTransaction::Open() { return g_open_transaction; }

void OutputTransaction::Discard() {
  for (const Staged& s : staged_) {
    ::unlink(s.tmp_path.c_str());
    ReleaseTemporary(s.slot);
  }
  staged_.clear();
}

void OutputTransaction::Commit() {
  if (g_open_transaction == this) g_open_transaction = nullptr;
  std::vector<Staged> order;
  for (const Staged& s : staged_)
    if (s.through) order.push_back(s);
  for (const Staged& s : staged_)
    if (!s.through) order.push_back(s);
  for (size_t k = 0; k < order.size(); ++k) {
    try {
      PlaceOutput(order[k]);
    } catch (...) {
      staged_.assign(order.begin() + static_cast<std::ptrdiff_t>(k) + 1, order.end());
      throw;  // the destructor removes the rest
    }
  }
  staged_.clear();
}

namespace {

[[noreturn]] void Fail(const OutputTransaction::Staged& s, const std::string& what) {
  const int err = errno;
  ::unlink(s.tmp_path.c_str());
  ReleaseTemporary(s.slot);
  throw Error(s.shown.empty() ? s.path : s.shown, 0, what + ": " + std::strerror(err) + "; nothing written");
}

// A device or FIFO gets the staged bytes written into it, as `cat > dev`
// would: /dev/null takes them, /dev/full fails with ENOSPC, a FIFO waits for
// its reader.
void WriteThrough(const OutputTransaction::Staged& s) {
  const int in = ::open(s.tmp_path.c_str(), O_RDONLY);
  if (in < 0) Fail(s, "cannot read the staged output");
  const int out = ::open(s.path.c_str(), O_WRONLY);
  if (out < 0) {
    ::close(in);
    Fail(s, "cannot open output");
  }
  std::vector<char> buf(1 << 16);
  bool ok = true;
  for (;;) {
    const ssize_t n = ::read(in, buf.data(), buf.size());
    if (n == 0) break;
    if (n < 0) { if (errno == EINTR) continue; ok = false; break; }
    for (ssize_t done = 0; done < n;) {
      const ssize_t w = ::write(out, buf.data() + done, static_cast<size_t>(n - done));
      if (w < 0) { if (errno == EINTR) continue; ok = false; break; }
      done += w;
    }
    if (!ok) break;
  }
  const int err = errno;
  ::close(in);
  if (::close(out) != 0 && ok) ok = false;
  errno = err;
  if (!ok) Fail(s, "cannot write output");
  ::unlink(s.tmp_path.c_str());
}

void PlaceOutput(const OutputTransaction::Staged& s) {
  if (s.through)
    WriteThrough(s);
  else if (std::rename(s.tmp_path.c_str(), s.path.c_str()) != 0)
    Fail(s, "cannot rename output into place");
  ReleaseTemporary(s.slot);
}

}  // namespace

void WriteFileAtomic(const std::string& path, std::string_view content) {
  AtomicOutput out(path);
  out.Write(content);
  out.Commit();
}

namespace {

bool SameFile(const struct stat& a, const struct stat& b) { return a.st_dev == b.st_dev && a.st_ino == b.st_ino; }

// The path as the file system resolves it (symlinks, "..", "."), also for a
// file not yet there: two spellings of one new output compare equal.
std::string Resolved(const std::string& path) {
  std::error_code ec;
  const auto p = std::filesystem::weakly_canonical(std::filesystem::absolute(path, ec), ec);
  return ec ? path : p.string();
}

}  // namespace

void RefuseOutputsThatAreInputs(const std::vector<NamedPath>& outputs, const std::vector<NamedPath>& inputs) {
  for (size_t k = 0; k < outputs.size(); ++k) {
    const NamedPath& o = outputs[k];
    if (o.path.empty()) continue;
    struct stat so;
    const bool exists = ::stat(o.path.c_str(), &so) == 0;
    if (exists && !S_ISREG(so.st_mode) && !S_ISDIR(so.st_mode)) continue;  // devices, FIFOs: written through
    for (const NamedPath& i : inputs) {
      struct stat si;
      if (i.path.empty() || !exists || ::stat(i.path.c_str(), &si) != 0 || !SameFile(so, si)) continue;
      throw Error(o.path, 0,
                  o.option + " names the same file as the input " + i.option + " " + i.path +
                      ": writing it would destroy the input; give another output name. Nothing written");
    }
    for (size_t j = 0; j < k; ++j) {
      const NamedPath& p = outputs[j];
      if (p.path.empty()) continue;
      struct stat sp;
      const bool same = (exists && ::stat(p.path.c_str(), &sp) == 0 && SameFile(so, sp)) ||
                        Resolved(o.path) == Resolved(p.path);
      if (same)
        throw Error(o.path, 0, o.option + " and " + p.option + " name the same file: one would overwrite the other; nothing written");
    }
  }
}

void InstallOutputCleanup() {
  struct sigaction sa {};
  sa.sa_handler = RemoveTemporariesAndDie;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESETHAND;
  for (const int sig : {SIGINT, SIGTERM, SIGHUP}) ::sigaction(sig, &sa, nullptr);
}

}  // namespace gyrocal
