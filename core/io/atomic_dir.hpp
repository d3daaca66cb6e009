// Results appear atomically: everything is written into a hidden temporary sibling of the
// target directory, which is renamed onto the target only by commit(). If the object is
// destroyed without commit() (error, exception), the temporary is removed and the target is
// untouched. A target that exists is replaced only if it looks like a trackdyn result
// (contains run.json or study.json) or is empty; anything else is refused.
//
// The temporary is ".NAME.tmp-PID@HOST" beside the target (".NAME.old-PID@HOST" while an old
// target is replaced). A process that dies without unwinding (SIGKILL, a crash: what no signal
// handler catches, io/interrupt.hpp) leaves its temporary behind; the next AtomicDirectory for
// the same target removes every such folder of this host whose process no longer exists.
#pragma once

#include <filesystem>
#include <string>

namespace trackdyn::io {

class AtomicDirectory {
 public:
  explicit AtomicDirectory(std::filesystem::path target);
  ~AtomicDirectory();
  AtomicDirectory(const AtomicDirectory&) = delete;
  AtomicDirectory& operator=(const AtomicDirectory&) = delete;

  /// Where to write now.
  [[nodiscard]] const std::filesystem::path& path() const { return temporary_; }
  [[nodiscard]] const std::filesystem::path& target() const { return target_; }
  /// Move the finished results into place. Throws io::Interrupted instead when SIGINT/SIGTERM
  /// has arrived (see io/interrupt.hpp): an interrupted command never publishes.
  void commit();
  /// Keep the temporary as DIR.partial (for --keep-partial) instead of deleting it, with a
  /// marker file PARTIAL_RESULTS_README.txt that says the results are partial and why (`reason`).
  std::filesystem::path keep_as_partial(const std::string& reason);

  /// Paths of all live temporaries (for signal handlers that must clean up).
  static void remove_all_live() noexcept;
  /// Removes the temporaries of `target` left by processes of this host that no longer exist;
  /// returns how many (the constructor calls it).
  static std::size_t remove_stale(const std::filesystem::path& target) noexcept;

 private:
  std::filesystem::path target_;
  std::filesystem::path temporary_;
  bool done_ = false;
};

}  // namespace trackdyn::io
