#include "pipekit/data.hpp"

#include <dlfcn.h>

#include <cstdlib>
#include <system_error>

namespace pipekit {

namespace fs = std::filesystem;

std::vector<fs::path> data_dirs() {
  std::vector<fs::path> out;
  std::error_code ec;
  auto add = [&](const fs::path& p) {
    if (p.empty() || !fs::is_directory(p, ec)) return;
    for (const fs::path& q : out)
      if (fs::equivalent(q, p, ec)) return;
    out.push_back(p);
  };
  if (const char* env = std::getenv("PIPEKIT_DATA_PATH"); env != nullptr) {
    const std::string s(env);
    std::size_t start = 0;
    while (start <= s.size()) {
      const std::size_t end = s.find(':', start);
      add(s.substr(start, end == std::string::npos ? std::string::npos : end - start));
      if (end == std::string::npos) break;
      start = end + 1;
    }
  }
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&data_dirs), &info) != 0 && info.dli_fname != nullptr) {
    const fs::path lib = fs::canonical(info.dli_fname, ec);
    if (!ec) add(lib.parent_path().parent_path() / "share" / "pipekit");
  }
#ifdef PIPEKIT_SOURCE_DIR
  add(PIPEKIT_SOURCE_DIR);
#endif
  return out;
}

fs::path find_data_file(std::string_view relative) {
  std::error_code ec;
  for (const fs::path& d : data_dirs()) {
    fs::path p = d / relative;
    if (fs::exists(p, ec)) return p;
  }
  return {};
}

std::string data_dirs_text() {
  std::string s;
  for (const fs::path& d : data_dirs()) s += (s.empty() ? "'" : ", '") + d.string() + "'";
  return s.empty() ? "(none)" : s;
}

}  // namespace pipekit
