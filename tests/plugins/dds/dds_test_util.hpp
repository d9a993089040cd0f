#pragma once
// Per-test domain ids and topic names, so that tests run in parallel (ctest -j) never see each other.
#include <unistd.h>

#include <string>

namespace pipekit::dds::test {

/// A domain id in 1 ... 160 from the process id and a per-test salt.
inline int unique_domain(int salt) { return 1 + static_cast<int>((static_cast<unsigned>(::getpid()) * 7U + static_cast<unsigned>(salt)) % 160U); }

/// "/pipekit_test/<what>_<pid>".
inline std::string unique_topic(const std::string& what) { return "/pipekit_test/" + what + "_" + std::to_string(::getpid()); }

}  // namespace pipekit::dds::test
