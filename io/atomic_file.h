// atomic_file.h: outputs that appear whole or not at all, and never over an
// input.
//
// Data goes to a temporary file in the destination's folder; Commit() flushes,
// fsyncs and renames it over the destination. Destroying an uncommitted
// output removes the temporary file, so a failed run never leaves a half file
// and never touches an existing one. A destination that exists and is not a
// regular file (a device such as /dev/null or /dev/full, a FIFO, a terminal)
// is never renamed over: its bytes are staged in the temporary folder and
// written through to it on Commit, whose failure (ENOSPC on /dev/full) is an
// error. Temporaries are named ".NAME.gyrocal-PID.XXXXXX", so a later run
// sweeps those of a process that no longer exists (a kill -9), and
// InstallOutputCleanup removes this process's own on SIGINT and SIGTERM.
#pragma once

#include <sys/types.h>

#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace gyrocal {

class AtomicOutput {
 public:
  explicit AtomicOutput(std::string path);  // throws Error if the folder is not writable
  ~AtomicOutput();
  AtomicOutput(const AtomicOutput&) = delete;
  AtomicOutput& operator=(const AtomicOutput&) = delete;

  void Write(std::string_view bytes);  // throws Error on a short write (full disk)
  // Flushes and fsyncs the temporary file: the bytes are on disk, the
  // destination not yet touched. Throws Error. Commit calls it.
  void Finish();
  void Commit();                       // throws Error; the destination is untouched then
  const std::string& path() const { return path_; }

 private:
  void Fail(const std::string& what);
  void StartWriteback();
  static constexpr int64_t kWritebackBytes = int64_t{16} << 20;
  int64_t written_ = 0, writeback_from_ = 0;
  std::string path_;    // as given, for messages
  std::string target_;  // where the bytes go: path_, or the file a link to a regular file points at
  std::string tmp_path_;
  std::FILE* file_ = nullptr;
  bool committed_ = false, finished_ = false;
  bool through_ = false;  // the destination is a device or FIFO: written through on Commit
  int slot_ = -1;         // this temporary's place in the signal handler's list
};

// A run's outputs, committed together. While a transaction is open on this
// thread, an output's Commit() only finishes it (every byte on disk) and
// hands it to the transaction; the transaction's Commit() then puts them all
// in place, devices and FIFOs first (they can refuse their bytes: ENOSPC),
// then the renames. A transaction destroyed without Commit (an error thrown
// on the way) removes every output staged in it: none of the destinations is
// touched. The program opens one per command; a library caller may too.
class OutputTransaction {
 public:
  OutputTransaction();   // throws Error when one is already open on this thread
  ~OutputTransaction();
  OutputTransaction(const OutputTransaction&) = delete;
  OutputTransaction& operator=(const OutputTransaction&) = delete;
  void Commit();  // throws Error; then the outputs not yet in place are removed

  struct Staged {
    std::string tmp_path, path;  // path: where the bytes go (a link's target)
    bool through = false;
    int slot = -1;
    std::string shown;  // the name the user gave, for messages
  };

 private:
  friend class AtomicOutput;
  static OutputTransaction* Open();
  void Stage(Staged s) { staged_.push_back(std::move(s)); }
  void Discard();
  std::vector<Staged> staged_;
};

// The whole content at once.
void WriteFileAtomic(const std::string& path, std::string_view content);

// A file a command names, with the option that names it (for messages).
struct NamedPath {
  std::string option;  // e.g. "--out"
  std::string path;
};

// Refuses, before any work, an output that is the same file as an input
// (device and inode, after symbolic links: "./d.csv", "../x/d.csv" and a
// link all count), and two outputs that are the same file. Throws Error
// naming both options. Empty paths are skipped.
void RefuseOutputsThatAreInputs(const std::vector<NamedPath>& outputs, const std::vector<NamedPath>& inputs);

// Removes this process's uncommitted temporaries on SIGINT and SIGTERM, then
// ends it as the signal would. The program calls it once; a library user
// (the Python module) need not.
void InstallOutputCleanup();

}  // namespace gyrocal
