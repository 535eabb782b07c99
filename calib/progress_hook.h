// progress_hook.h: long work says how far it is, and can be stopped.
//
// A caller installs a hook for the work it starts (the Python bindings: the
// user's progress callback and a check for Ctrl-C). The work calls
// ReportProgress between its steps, always from the thread that started it
// and never while helper threads of its own run, so the hook may throw to
// stop the work: the exception leaves the library as any error does. Without
// a hook (the program, which draws its own progress line) a report costs a
// thread-local read.
#pragma once

#include <functional>
#include <string>

namespace gyrocal {

// stage: what is being done ("reading data.csv", "fit", "allan"); fraction:
// of that stage, 0 to 1.
using ProgressHook = std::function<void(const std::string& stage, double fraction)>;

// Installs a hook on this thread for its lifetime (the previous one back
// after it).
class ProgressHookScope {
 public:
  explicit ProgressHookScope(ProgressHook hook);
  ~ProgressHookScope();
  ProgressHookScope(const ProgressHookScope&) = delete;
  ProgressHookScope& operator=(const ProgressHookScope&) = delete;

 private:
  ProgressHook hook_;
  const ProgressHook* previous_;
};

bool HasProgressHook();
void ReportProgress(const std::string& stage, double fraction);

}  // namespace gyrocal
