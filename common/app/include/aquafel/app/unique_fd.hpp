#pragma once
/// A file descriptor with one owner: closed when the owner goes, moved but never copied (a copy
/// would close it twice).
#include <unistd.h>

#include <string>
#include <utility>

namespace aquafel::app {

class UniqueFd {
 public:
  UniqueFd() = default;
  explicit UniqueFd(int fd) : fd_(fd) {}
  UniqueFd(const UniqueFd&) = delete;
  UniqueFd& operator=(const UniqueFd&) = delete;
  UniqueFd(UniqueFd&& o) noexcept : fd_(std::exchange(o.fd_, -1)) {}
  UniqueFd& operator=(UniqueFd&& o) noexcept {
    if (this != &o) reset(std::exchange(o.fd_, -1));
    return *this;
  }
  ~UniqueFd() { reset(); }

  int get() const { return fd_; }
  explicit operator bool() const { return fd_ >= 0; }
  /// Closes the descriptor held (if any) and holds `fd`.
  void reset(int fd = -1) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = fd;
  }

 private:
  int fd_ = -1;
};

/// A UDP socket on IPv4 `addr`:`port`: bound and non-blocking (`bind_it`, to read) or connected
/// (to write). Throws std::invalid_argument (bad address) or std::runtime_error (socket, bind,
/// connect) naming the address; the socket is closed on every error path.
UniqueFd open_udp(const std::string& addr, int port, bool bind_it);

}  // namespace aquafel::app
