#include "io/atomic_dir.hpp"

#include "io/interrupt.hpp"

#include <signal.h>
#include <unistd.h>
#include <cerrno>
#include <charconv>
#include <fstream>
#include <mutex>
#include <random>
#include <set>
#include <stdexcept>
#include <string>

namespace trackdyn::io {

namespace fs = std::filesystem;

namespace {
std::mutex live_mutex;
std::set<std::string>& live() {
  static std::set<std::string> s;
  return s;
}

std::string host() {
  char b[256] = {0};
  if (::gethostname(b, sizeof b - 1) != 0) return "unknown";
  std::string h = b;
  for (auto& c : h)
    if (c == '/') c = '_';
  return h;
}

/// ".NAME.KIND-PID@HOST" of this process.
std::string sibling(const fs::path& target, const char* kind) {
  return "." + target.filename().string() + "." + kind + "-" + std::to_string(::getpid()) + "@" + host();
}
}  // namespace

std::size_t AtomicDirectory::remove_stale(const fs::path& target) noexcept {
  std::size_t removed = 0;
  try {
    std::error_code ec;
    const fs::path parent = target.has_parent_path() ? target.parent_path() : fs::path(".");
    const std::string me = host();
    for (const auto& entry : fs::directory_iterator(parent, ec)) {
      const std::string name = entry.path().filename().string();
      for (const char* kind : {".tmp-", ".old-"}) {
        const std::string prefix = "." + target.filename().string() + kind;
        if (name.rfind(prefix, 0) != 0) continue;
        // PID, then "@HOST" (names from before the host was added have none: this host's).
        const std::string rest = name.substr(prefix.size());
        const auto at = rest.find('@');
        const std::string pid_text = rest.substr(0, at);
        if (at != std::string::npos && rest.substr(at + 1) != me) continue;
        long pid = 0;
        const auto [end, err] = std::from_chars(pid_text.data(), pid_text.data() + pid_text.size(), pid);
        if (err != std::errc() || end != pid_text.data() + pid_text.size() || pid <= 0) continue;
        if (pid == ::getpid() || ::kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH) continue;
        std::error_code rm;
        fs::remove_all(entry.path(), rm);
        if (!rm) ++removed;
      }
    }
  } catch (...) {
    // (best effort: a folder we cannot list or remove stays)
  }
  return removed;
}

AtomicDirectory::AtomicDirectory(fs::path target) : target_(fs::absolute(target).lexically_normal()) {
  if (!target_.has_filename()) target_ = target_.parent_path();  // "out/" names "out"
  std::error_code ec;
  if (fs::exists(target_, ec)) {
    if (!fs::is_directory(target_, ec))
      throw std::runtime_error("output " + target_.string() + " exists and is not a directory");
    const bool ours =
        fs::exists(target_ / "run.json") || fs::exists(target_ / "study.json") || fs::is_empty(target_, ec);
    if (!ours)
      throw std::runtime_error(
          "output directory " + target_.string() +
          " exists and does not hold trackdyn results; choose another --out or remove it");
  }
  const fs::path parent = target_.has_parent_path() ? target_.parent_path() : fs::path(".");
  fs::create_directories(parent, ec);
  if (ec) throw std::runtime_error("cannot create " + parent.string() + ": " + ec.message());
  remove_stale(target_);
  temporary_ = parent / sibling(target_, "tmp");
  fs::remove_all(temporary_, ec);
  fs::create_directory(temporary_, ec);
  if (ec)
    throw std::runtime_error("cannot create output directory in " + parent.string() + ": " + ec.message());
  std::lock_guard<std::mutex> lock(live_mutex);
  live().insert(temporary_.string());
}

AtomicDirectory::~AtomicDirectory() {
  if (done_) return;
  std::error_code ec;
  fs::remove_all(temporary_, ec);
  std::lock_guard<std::mutex> lock(live_mutex);
  live().erase(temporary_.string());
}

void AtomicDirectory::commit() {
  throw_if_interrupted();
  std::error_code ec;
  fs::path old;
  if (fs::exists(target_, ec)) {
    old = target_.parent_path() / sibling(target_, "old");
    fs::remove_all(old, ec);
    fs::rename(target_, old, ec);
    if (ec) throw std::runtime_error("cannot replace " + target_.string() + ": " + ec.message());
  }
  fs::rename(temporary_, target_, ec);
  if (ec) throw std::runtime_error("cannot move results to " + target_.string() + ": " + ec.message());
  if (!old.empty()) fs::remove_all(old, ec);
  done_ = true;
  std::lock_guard<std::mutex> lock(live_mutex);
  live().erase(temporary_.string());
}

fs::path AtomicDirectory::keep_as_partial(const std::string& reason) {
  const fs::path partial = target_.string() + ".partial";
  std::ofstream(temporary_ / "PARTIAL_RESULTS_README.txt")
      << "These results are PARTIAL and must not be used as complete results.\n"
      << "trackdyn stopped before the end: " << reason << "\n";
  std::error_code ec;
  fs::remove_all(partial, ec);
  fs::rename(temporary_, partial, ec);
  if (ec) throw std::runtime_error("cannot keep partial results: " + ec.message());
  done_ = true;
  std::lock_guard<std::mutex> lock(live_mutex);
  live().erase(temporary_.string());
  return partial;
}

void AtomicDirectory::remove_all_live() noexcept {
  // Called from a signal handler path (after the flag is seen), not inside the handler itself.
  std::error_code ec;
  for (const auto& p : live()) fs::remove_all(p, ec);
  live().clear();
}

}  // namespace trackdyn::io
