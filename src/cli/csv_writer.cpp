#include "csv_writer.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cstring>

#include "number_format.hpp"
#include "output_dir.hpp"

namespace iapf::cli {

namespace {
constexpr std::size_t kBufferSize = std::size_t(1) << 20;  // 1 MiB per file
constexpr std::size_t kMaxNumber = 1 + kG9Chars;           // a comma and a number
}  // namespace

CsvFile::~CsvFile() { discard(); }

bool CsvFile::open(const std::string& final_path) {
  final_path_ = final_path;
  temp_path_ = final_path + ".tmp";
  // Exclusively, never through a link: a planted NAME.tmp symlink must not make this run write
  // into the file it points to (issue 13).
  const int flags = O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC;
  int fd = ::open(temp_path_.c_str(), flags, 0666);
  if (fd < 0 && errno == EEXIST) {
    // Left by a run that was killed (SIGKILL, a power cut), or planted. The caller holds the
    // directory's lock (OutputLock), so no live run owns it. A directory is not ours to remove;
    // anything else is unlinked (a symlink itself, never its target) and created afresh.
    struct stat st {};
    if (::lstat(temp_path_.c_str(), &st) == 0 && S_ISDIR(st.st_mode)) {
      errno = EISDIR;
      fail("cannot create " + temp_path_);
      temp_path_.clear();  // not ours: discard() must not touch it
      return false;
    }
    if (::unlink(temp_path_.c_str()) != 0) {
      fail("cannot remove the stale " + temp_path_);
      temp_path_.clear();
      return false;
    }
    stale_removed_ = true;
    fd = ::open(temp_path_.c_str(), flags, 0666);
  }
  if (fd < 0) {
    fail("cannot create " + temp_path_);
    temp_path_.clear();  // never created by us: nothing to remove
    return false;
  }
  register_temporary(temp_path_);
  file_ = ::fdopen(fd, "wb");
  if (!file_) {
    fail("cannot open " + temp_path_);
    ::close(fd);
    return false;
  }
  buffer_.reset(new char[kBufferSize]);  // uninitialised: see the member's comment
  capacity_ = kBufferSize;
  return true;
}

void CsvFile::fail(const std::string& what) {
  if (failed_) return;
  failed_ = true;
  error_ = what + ": " + std::strerror(errno);
}

void CsvFile::flush() {
  if (used_ == 0) return;
  if (file_ && !failed_) {
    errno = 0;
    if (std::fwrite(buffer_.get(), 1, used_, file_) != used_) fail("cannot write " + temp_path_);
  }
  used_ = 0;
}

void CsvFile::field(double v) {
  reserve(kMaxNumber);
  separator();
  // std::to_chars(general, 9)'s output, in a quarter of its time (number_format.hpp): formatting
  // was an eighth of the diamond's whole run.
  used_ = static_cast<std::size_t>(format_g9(buffer_.get() + used_, v) - buffer_.get());
}

void CsvFile::field(long long v) {
  reserve(kMaxNumber);
  separator();
  const auto r = std::to_chars(buffer_.get() + used_, buffer_.get() + used_ + kMaxNumber - 1, v);
  used_ = static_cast<std::size_t>(r.ptr - buffer_.get());
}

void CsvFile::field(std::string_view text) {
  reserve(text.size() + 1);
  separator();
  if (text.size() >= capacity_) {  // longer than the buffer: straight through
    flush();
    if (file_ && !failed_ && std::fwrite(text.data(), 1, text.size(), file_) != text.size())
      fail("cannot write " + temp_path_);
    return;
  }
  std::memcpy(buffer_.get() + used_, text.data(), text.size());
  used_ += text.size();
}

void CsvFile::text(std::string_view text) {
  if (text.size() >= capacity_) {
    flush();
    if (file_ && !failed_ && std::fwrite(text.data(), 1, text.size(), file_) != text.size())
      fail("cannot write " + temp_path_);
    return;
  }
  reserve(text.size());
  std::memcpy(buffer_.get() + used_, text.data(), text.size());
  used_ += text.size();
}

void CsvFile::empty_field() {
  reserve(1);
  separator();
}

void CsvFile::end_row() {
  reserve(1);
  buffer_[used_++] = '\n';
  row_start_ = true;
  ++rows_;
}

void CsvFile::header(std::string_view names) {
  field(names);
  end_row();
  --rows_;  // rows() counts data rows
}

bool CsvFile::finish(bool durable) {
  if (!file_) {
    if (!failed_) fail("not open: " + temp_path_);
    return false;
  }
  flush();
  errno = 0;
  if (std::fflush(file_) != 0) fail("cannot write " + temp_path_);
  // --durable: on disk before it replaces an earlier result, so that a power loss after the
  // rename cannot leave a complete-looking name on empty or missing blocks. Not by default: the
  // five fsync()s cost the diamond's run 10-30 ms of waiting here, three times its computing.
  errno = 0;
  if (durable && !failed_ && ::fsync(::fileno(file_)) != 0 && errno != EINVAL && errno != EROFS)
    fail("cannot write " + temp_path_);
  errno = 0;
  if (std::fclose(file_) != 0) fail("cannot close " + temp_path_);
  file_ = nullptr;
  return !failed_;
}

bool CsvFile::publish() {
  if (failed_ || file_) return false;
  errno = 0;
  if (std::rename(temp_path_.c_str(), final_path_.c_str()) != 0) {
    fail("cannot rename " + temp_path_ + " to " + final_path_);
    return false;
  }
  committed_ = true;
  unregister_temporary(temp_path_);
  return true;
}

bool CsvFile::commit() {
  if (finish() && publish()) return true;
  discard();
  return false;
}

std::string CsvFile::discard() {
  if (file_) {
    std::fclose(file_);
    file_ = nullptr;
  }
  used_ = 0;
  if (committed_ || temp_path_.empty()) return "";
  const std::string removed = temp_path_;
  // unlink, not std::remove: a directory that happens to have the temporary's name is not ours.
  const bool existed = ::unlink(temp_path_.c_str()) == 0;
  unregister_temporary(temp_path_);
  temp_path_.clear();
  return existed ? removed : "";
}

}  // namespace iapf::cli
