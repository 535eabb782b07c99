#include "calib/progress_hook.h"

#include <utility>

namespace gyrocal {

namespace {
thread_local const ProgressHook* current_hook = nullptr;
}  // namespace

ProgressHookScope::ProgressHookScope(ProgressHook hook) : hook_(std::move(hook)), previous_(current_hook) {
  current_hook = hook_ ? &hook_ : previous_;
}

ProgressHookScope::~ProgressHookScope() { current_hook = previous_; }

bool HasProgressHook() { return current_hook != nullptr; }

void ReportProgress(const std::string& stage, double fraction) {
  if (current_hook) (*current_hook)(stage, fraction);
}

}  // namespace gyrocal
