#include "nodes/capture/url_diagnosis.hpp"

#include <fcntl.h>
#include <netdb.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <map>

namespace hf::nodes {
namespace {

struct Url {
  std::string scheme, host, port;
};

Url split(const std::string& url) {
  Url u;
  const auto colon = url.find("://");
  u.scheme = url.substr(0, colon);
  std::string rest = url.substr(colon + 3);
  rest = rest.substr(0, rest.find_first_of("/?#"));
  if (const auto at = rest.rfind('@'); at != std::string::npos) rest = rest.substr(at + 1);
  if (!rest.empty() && rest[0] == '[') {  // [IPv6]:port
    const auto close = rest.find(']');
    u.host = rest.substr(1, close - 1);
    if (close != std::string::npos && close + 1 < rest.size() && rest[close + 1] == ':')
      u.port = rest.substr(close + 2);
  } else if (const auto c = rest.rfind(':'); c != std::string::npos) {
    u.host = rest.substr(0, c);
    u.port = rest.substr(c + 1);
  } else {
    u.host = rest;
  }
  return u;
}

const std::map<std::string, std::string> kTcpPorts = {{"http", "80"},   {"https", "443"},
                                                      {"rtsp", "554"},  {"rtsps", "322"},
                                                      {"rtmp", "1935"}, {"tcp", ""}};

// "" when a TCP connection to `ai` opens within timeout_ms, otherwise why not.
std::string try_connect(const addrinfo* ai, int timeout_ms) {
  const int fd =
      ::socket(ai->ai_family, ai->ai_socktype | SOCK_NONBLOCK | SOCK_CLOEXEC, ai->ai_protocol);
  if (fd < 0) return std::strerror(errno);
  std::string why;
  if (::connect(fd, ai->ai_addr, ai->ai_addrlen) != 0) {
    if (errno != EINPROGRESS) {
      why = std::strerror(errno);
    } else {
      pollfd p{fd, POLLOUT, 0};
      const int n = ::poll(&p, 1, timeout_ms);
      int err = 0;
      socklen_t len = sizeof err;
      if (n == 0)
        why = "no answer within " + std::to_string(timeout_ms) + " ms";
      else if (n < 0 || ::getsockopt(fd, SOL_SOCKET, SO_ERROR, &err, &len) != 0)
        why = std::strerror(errno);
      else if (err != 0)
        why = std::strerror(err);
    }
  }
  ::close(fd);
  return why;
}

}  // namespace

std::string diagnose_url(const std::string& url, int timeout_ms) {
  if (url.find("://") == std::string::npos) return "not a URL";
  const Url u = split(url);
  if (u.host.empty()) return "the URL names no host";
  const auto known = kTcpPorts.find(u.scheme);
  const std::string port = !u.port.empty()                                      ? u.port
                           : known != kTcpPorts.end() && !known->second.empty() ? known->second
                                                                                : "";
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  addrinfo* res = nullptr;
  if (const int rc =
          ::getaddrinfo(u.host.c_str(), port.empty() ? nullptr : port.c_str(), &hints, &res);
      rc != 0)
    return "cannot resolve host '" + u.host + "' (" + ::gai_strerror(rc) + ")";
  std::string why;
  if (known != kTcpPorts.end() && !port.empty()) {
    const std::string where = u.host + ":" + port;
    for (const addrinfo* ai = res; ai; ai = ai->ai_next) {
      why = try_connect(ai, timeout_ms);
      if (why.empty()) break;
    }
    why = why.empty() ? where +
                            " accepts connections, but the stream there is not one FFmpeg "
                            "can read (a wrong path, a login needed, or a format it lacks)"
                      : "cannot connect to " + where + " (" + why + ")";
  } else {
    why = "host '" + u.host +
          "' resolves; the stream did not open (no answer, or not a stream "
          "FFmpeg can read)";
  }
  ::freeaddrinfo(res);
  return why;
}

}  // namespace hf::nodes
