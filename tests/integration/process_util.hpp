// Starting and stopping real processes from multi-process tests: the runtime's
// Process (the one dynavoid-run uses).
#pragma once

#include "dynavoid/runtime/process.hpp"

namespace dynavoid::test {
using runtime::Process;
inline std::string read_file(const std::string& path) { return runtime::read_text_file(path); }
}  // namespace dynavoid::test
