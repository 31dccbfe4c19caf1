// Helpers of the viewer's tests: a scratch folder, running commands, a minimal WebSocket client
// written from RFC 6455 (independent of the server's library), and PNG pixels.
#pragma once

#include <arpa/inet.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <png.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <future>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "io/runner.h"
#include "io/view/live_hook.h"

namespace cfswarm::view_test {

// A fresh folder under the system's temporary directory, removed at the end.
class ScratchDir {
 public:
  explicit ScratchDir(const std::string& name) {
    path_ = std::filesystem::temp_directory_path() /
            ("cfswarm_view_" + name + "_" + std::to_string(::getpid()));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  std::string operator/(const std::string& file) const { return (path_ / file).string(); }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

inline std::string Quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

struct CommandResult {
  int status = -1;     // exit status
  std::string output;  // stdout and stderr
};

inline CommandResult RunCommand(const std::string& command) {
  CommandResult result;
  std::FILE* pipe = ::popen((command + " 2>&1").c_str(), "r");
  if (!pipe) return result;
  char buffer[4096];
  std::size_t n;
  while ((n = std::fread(buffer, 1, sizeof(buffer), pipe)) > 0) result.output.append(buffer, n);
  const int raw = ::pclose(pipe);
  result.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  return result;
}

inline std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

inline void WriteFile(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

// A TCP connection to 127.0.0.1:port with a receive timeout, so that no test can hang.
inline int Connect(int port, int receive_buffer_bytes = 0) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  if (fd < 0) throw std::runtime_error("socket failed");
  if (receive_buffer_bytes > 0) {
    ::setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &receive_buffer_bytes, sizeof(receive_buffer_bytes));
  }
  timeval timeout{10, 0};
  ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &timeout, sizeof(timeout));
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(static_cast<std::uint16_t>(port));
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::connect(fd, reinterpret_cast<const sockaddr*>(&address), sizeof(address)) != 0) {
    ::close(fd);
    throw std::runtime_error("cannot connect to port " + std::to_string(port));
  }
  return fd;
}

inline void SendAll(int fd, const std::string& data) {
  std::size_t done = 0;
  while (done < data.size()) {
    const ssize_t n = ::send(fd, data.data() + done, data.size() - done, MSG_NOSIGNAL);
    if (n <= 0) throw std::runtime_error("send failed");
    done += static_cast<std::size_t>(n);
  }
}

// The whole HTTP response (headers and body) to GET path; the server closes or we stop at the
// announced Content-Length.
inline std::string HttpGet(int port, const std::string& path) {
  const int fd = Connect(port);
  SendAll(fd, "GET " + path + " HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n");
  std::string response;
  char buffer[65536];
  for (;;) {
    const ssize_t n = ::recv(fd, buffer, sizeof(buffer), 0);
    if (n <= 0) break;
    response.append(buffer, static_cast<std::size_t>(n));
    const std::size_t end = response.find("\r\n\r\n");
    const std::size_t length_at = response.find("Content-Length: ");
    if (end != std::string::npos && length_at != std::string::npos && length_at < end) {
      const std::size_t length = std::stoul(response.substr(length_at + 16));
      if (response.size() >= end + 4 + length) break;
    }
  }
  ::close(fd);
  return response;
}

// A WebSocket client: the opening handshake on connect, then whole messages (server frames are
// unmasked; fragments are joined).
class WsClient {
 public:
  explicit WsClient(int port, int receive_buffer_bytes = 0)
      : fd_(Connect(port, receive_buffer_bytes)) {
    SendAll(fd_,
            "GET /ws HTTP/1.1\r\nHost: 127.0.0.1\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
            "Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\nSec-WebSocket-Version: 13\r\n\r\n");
    // Read the response byte by byte, so nothing after it is consumed.
    char c;
    while (response_.find("\r\n\r\n") == std::string::npos) {
      if (::recv(fd_, &c, 1, 0) != 1) break;
      response_ += c;
    }
  }
  ~WsClient() { ::close(fd_); }
  WsClient(const WsClient&) = delete;
  WsClient& operator=(const WsClient&) = delete;

  // "HTTP/1.1 101 ..." when the upgrade worked.
  const std::string& handshake() const { return response_; }
  bool upgraded() const { return response_.rfind("HTTP/1.1 101", 0) == 0; }

  // The next text (1) or binary (2) message; false on close, error or a 10 s silence.
  bool Read(std::string* payload, int* opcode) {
    payload->clear();
    for (;;) {
      unsigned char head[2];
      if (!ReadExact(head, 2)) return false;
      const bool fin = (head[0] & 0x80) != 0;
      const int op = head[0] & 0x0f;
      std::uint64_t length = head[1] & 0x7f;
      if (length == 126) {
        unsigned char b[2];
        if (!ReadExact(b, 2)) return false;
        length = (std::uint64_t{b[0]} << 8) | b[1];
      } else if (length == 127) {
        unsigned char b[8];
        if (!ReadExact(b, 8)) return false;
        length = 0;
        for (unsigned char x : b) length = (length << 8) | x;
      }
      std::string data(length, '\0');
      if (length > 0 && !ReadExact(data.data(), length)) return false;
      if (op == 8) return false;          // close
      if (op == 9 || op == 10) continue;  // ping, pong
      if (op != 0) *opcode = op;
      *payload += data;
      if (fin) return true;
    }
  }

 private:
  bool ReadExact(void* out, std::size_t bytes) {
    auto* p = static_cast<char*>(out);
    while (bytes > 0) {
      const ssize_t n = ::recv(fd_, p, bytes, 0);
      if (n <= 0) return false;
      p += n;
      bytes -= static_cast<std::size_t>(n);
    }
    return true;
  }

  int fd_;
  std::string response_;
};

// An RGB image.
struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;
  std::array<int, 3> At(int x, int y) const {
    const std::size_t o = 3 * (static_cast<std::size_t>(y) * width + x);
    return {rgb[o], rgb[o + 1], rgb[o + 2]};
  }
};

inline bool ReadPng(const std::string& path, Image* image) {
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&png, path.c_str())) return false;
  png.format = PNG_FORMAT_RGB;
  image->width = static_cast<int>(png.width);
  image->height = static_cast<int>(png.height);
  image->rgb.resize(PNG_IMAGE_SIZE(png));
  const bool ok = png_image_finish_read(&png, nullptr, image->rgb.data(), 0, nullptr) != 0;
  png_image_free(&png);
  return ok;
}

// Runs a scenario with the live view on a free port in a thread of its own; joins at the end.
class LiveRun {
 public:
  LiveRun(RunOptions run, LiveViewOptions view) : stats_(std::make_shared<LiveServerStats>()) {
    view.port = 0;
    view.quiet = true;
    view.stats_out = stats_;
    view.on_listening = [this](int port) { port_.set_value(port); };
    run.quiet = true;
    run.hooks.push_back(LiveViewHook(view));
    thread_ = std::jthread([this, run] { status_ = RunScenario(run); });
  }
  // The port, once the server listens (0 if it did not within 60 s).
  int port() {
    auto future = port_.get_future();
    return future.wait_for(std::chrono::seconds(60)) == std::future_status::ready ? future.get()
                                                                                  : 0;
  }
  int Join() {
    thread_.join();
    return status_;
  }
  const LiveServerStats& stats() const { return *stats_; }

 private:
  std::shared_ptr<LiveServerStats> stats_;
  std::promise<int> port_;
  int status_ = -1;
  std::jthread thread_;
};

}  // namespace cfswarm::view_test
