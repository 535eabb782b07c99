// atomic_file.h: outputs that appear whole or not at all.
//
// Data goes to a temporary file in the destination's folder; Commit() flushes,
// fsyncs and renames it over the destination. Destroying an uncommitted
// output removes the temporary file, so a failed run never leaves a half file
// and never touches an existing one.
#pragma once

#include <cstdint>
#include <cstdio>
#include <string>
#include <string_view>

namespace gyrocal {

class AtomicOutput {
 public:
  explicit AtomicOutput(std::string path);  // throws Error if the folder is not writable
  ~AtomicOutput();
  AtomicOutput(const AtomicOutput&) = delete;
  AtomicOutput& operator=(const AtomicOutput&) = delete;

  void Write(std::string_view bytes);  // throws Error on a short write (full disk)
  void Commit();                       // throws Error; the destination is untouched then
  const std::string& path() const { return path_; }

 private:
  void Fail(const std::string& what);
  void StartWriteback();
  static constexpr int64_t kWritebackBytes = int64_t{16} << 20;
  int64_t written_ = 0, writeback_from_ = 0;
  std::string path_;
  std::string tmp_path_;
  std::FILE* file_ = nullptr;
  bool committed_ = false;
};

// The whole content at once.
void WriteFileAtomic(const std::string& path, std::string_view content);

}  // namespace gyrocal
