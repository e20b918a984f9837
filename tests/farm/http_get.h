#pragma once
// A minimal HTTP/1.0 client for the master's plain-HTTP endpoints, over 127.0.0.1 only.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <sstream>
#include <string>

namespace tessera::node::testing {

struct HttpReply {
  int status = 0;  // 0: no reply
  std::string headers;
  std::string body;
};

// GET `path` from 127.0.0.1:`port`; the reply ends when the server closes (HTTP/1.0).
inline HttpReply httpGet(int port, const std::string& path, const std::string& authorization) {
  HttpReply reply;
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  EXPECT_GE(fd, 0);
  if (fd < 0) return reply;
  timeval timeout{10, 0};
  ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &timeout, sizeof timeout);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(static_cast<uint16_t>(port));
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::connect(fd, reinterpret_cast<sockaddr*>(&address), sizeof address) != 0) {
    ::close(fd);
    return reply;
  }
  std::string request = "GET " + path + " HTTP/1.0\r\nHost: 127.0.0.1\r\n";
  if (!authorization.empty()) request += "Authorization: " + authorization + "\r\n";
  request += "\r\n";
  EXPECT_EQ(::send(fd, request.data(), request.size(), MSG_NOSIGNAL),
            static_cast<ssize_t>(request.size()));
  std::string raw;
  char buffer[4096];
  for (ssize_t n; (n = ::recv(fd, buffer, sizeof buffer, 0)) > 0;) raw.append(buffer, n);
  ::close(fd);
  const size_t headerEnd = raw.find("\r\n\r\n");
  if (headerEnd == std::string::npos) return reply;
  std::istringstream statusLine(raw.substr(0, raw.find("\r\n")));
  std::string version;
  statusLine >> version >> reply.status;
  reply.headers = raw.substr(0, headerEnd);
  reply.body = raw.substr(headerEnd + 4);
  return reply;
}

}  // namespace tessera::node::testing
