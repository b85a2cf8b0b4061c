#include "aquafel/app/unique_fd.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <sys/socket.h>

#include <cerrno>
#include <cstdint>
#include <cstring>
#include <stdexcept>

namespace aquafel::app {

UniqueFd open_udp(const std::string& addr, int port, bool bind_it) {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(port));
  if (port < 1 || port > 65535) throw std::invalid_argument("bad UDP port " + std::to_string(port));
  if (inet_pton(AF_INET, addr.c_str(), &a.sin_addr) != 1) throw std::invalid_argument("bad IPv4 address '" + addr + "'");
  UniqueFd fd(::socket(AF_INET, SOCK_DGRAM, 0));
  if (!fd) throw std::runtime_error("socket: " + std::string(std::strerror(errno)));
  if (bind_it) {
    if (::bind(fd.get(), reinterpret_cast<sockaddr*>(&a), sizeof a) != 0)
      throw std::runtime_error("cannot bind " + addr + ":" + std::to_string(port) + ": " + std::strerror(errno));
    ::fcntl(fd.get(), F_SETFL, O_NONBLOCK);
  } else if (::connect(fd.get(), reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
    throw std::runtime_error("cannot reach " + addr + ":" + std::to_string(port) + ": " + std::strerror(errno));
  }
  return fd;
}

}  // namespace aquafel::app
