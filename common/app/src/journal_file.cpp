#include "aquafel/app/journal_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <stdexcept>

namespace aquafel::app {
namespace {

std::uint32_t crc32(const char* data, std::size_t n) {
  static const std::array<std::uint32_t, 256> table = [] {
    std::array<std::uint32_t, 256> t{};
    for (std::uint32_t i = 0; i < 256; ++i) {
      std::uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  std::uint32_t c = 0xFFFFFFFFu;
  for (std::size_t i = 0; i < n; ++i) c = table[(c ^ static_cast<std::uint8_t>(data[i])) & 0xFF] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}

[[noreturn]] void fail(const std::string& path, const char* what) {
  throw std::runtime_error(path + ": " + what + ": " + std::strerror(errno));
}

}  // namespace

FileJournal::FileJournal(std::string path) : path_(std::move(path)) {
  fd_ = ::open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) fail(path_, "cannot open the journal");
  std::string all;
  char buf[65536];
  for (;;) {
    const ssize_t n = ::read(fd_, buf, sizeof buf);
    if (n < 0) fail(path_, "cannot read the journal");
    if (n == 0) break;
    all.append(buf, static_cast<std::size_t>(n));
  }
  std::size_t pos = 0;
  while (pos + 8 <= all.size()) {
    std::uint32_t len = 0, crc = 0;
    std::memcpy(&len, all.data() + pos, 4);
    std::memcpy(&crc, all.data() + pos + 4, 4);
    if (pos + 8 + len > all.size() || crc32(all.data() + pos + 8, len) != crc) break;
    records_.emplace_back(all.data() + pos + 8, len);
    pos += 8 + len;
  }
  torn_ = static_cast<long>(all.size() - pos);
  if (torn_ > 0 && ::ftruncate(fd_, static_cast<off_t>(pos)) != 0) fail(path_, "cannot cut the torn tail");
  if (::lseek(fd_, static_cast<off_t>(pos), SEEK_SET) < 0) fail(path_, "cannot seek");
}

FileJournal::~FileJournal() {
  if (fd_ >= 0) ::close(fd_);
}

void FileJournal::append(const std::string& record) {
  append_unsynced(record);
  if (fd_ >= 0 && ::fdatasync(fd_) != 0) fail(path_, "cannot sync the journal");
}

void FileJournal::append_unsynced(const std::string& record) {
  if (fd_ < 0) return;
  std::string frame(8, '\0');
  const auto len = static_cast<std::uint32_t>(record.size());
  const std::uint32_t crc = crc32(record.data(), record.size());
  std::memcpy(&frame[0], &len, 4);
  std::memcpy(&frame[4], &crc, 4);
  frame += record;
  std::size_t done = 0;
  while (done < frame.size()) {
    const ssize_t n = ::write(fd_, frame.data() + done, frame.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      fail(path_, "cannot append to the journal");
    }
    done += static_cast<std::size_t>(n);
  }
  records_.push_back(record);
}

void FileJournal::remove() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  ::unlink(path_.c_str());
}

}  // namespace aquafel::app
