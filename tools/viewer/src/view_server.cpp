#include "vf2/viewer/view_server.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <deque>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <mutex>
#include <sstream>

#include "vf2/core/supervisor.hpp"
#include "vf2/rtos/realtime.hpp"
#include "vf2/runtime/operator_requests.hpp"
#include "vf2/viewer/channels.hpp"

namespace vf2::viewer {

namespace {

using Clock = std::chrono::steady_clock;
using nlohmann::json;

// --- SHA-1 (FIPS 180-4), only for the WebSocket handshake's accept key -------------------------------
std::array<std::uint8_t, 20> sha1(const std::string& message) {
  std::uint32_t h[5] = {0x67452301u, 0xEFCDAB89u, 0x98BADCFEu, 0x10325476u, 0xC3D2E1F0u};
  std::string m = message;
  const std::uint64_t bits = static_cast<std::uint64_t>(message.size()) * 8u;
  m.push_back(static_cast<char>(0x80));
  while (m.size() % 64 != 56) m.push_back('\0');
  for (int i = 7; i >= 0; --i) m.push_back(static_cast<char>((bits >> (8 * i)) & 0xFF));
  auto rotl = [](std::uint32_t x, int n) { return (x << n) | (x >> (32 - n)); };
  for (std::size_t block = 0; block < m.size(); block += 64) {
    std::uint32_t w[80];
    for (int t = 0; t < 16; ++t) {
      const auto* p = reinterpret_cast<const unsigned char*>(m.data() + block + static_cast<std::size_t>(4 * t));
      w[t] = (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) | (std::uint32_t{p[2]} << 8) | std::uint32_t{p[3]};
    }
    for (int t = 16; t < 80; ++t) w[t] = rotl(w[t - 3] ^ w[t - 8] ^ w[t - 14] ^ w[t - 16], 1);
    std::uint32_t a = h[0], b = h[1], c = h[2], d = h[3], e = h[4];
    for (int t = 0; t < 80; ++t) {
      std::uint32_t f, k;
      if (t < 20) f = (b & c) | (~b & d), k = 0x5A827999u;
      else if (t < 40) f = b ^ c ^ d, k = 0x6ED9EBA1u;
      else if (t < 60) f = (b & c) | (b & d) | (c & d), k = 0x8F1BBCDCu;
      else f = b ^ c ^ d, k = 0xCA62C1D6u;
      const std::uint32_t tmp = rotl(a, 5) + f + e + k + w[t];
      e = d, d = c, c = rotl(b, 30), b = a, a = tmp;
    }
    h[0] += a, h[1] += b, h[2] += c, h[3] += d, h[4] += e;
  }
  std::array<std::uint8_t, 20> out{};
  for (std::size_t i = 0; i < 20; ++i) out[i] = static_cast<std::uint8_t>((h[i / 4] >> (24 - 8 * (i % 4))) & 0xFF);
  return out;
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}
std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  const auto e = s.find_last_not_of(" \t\r");
  return b == std::string::npos ? "" : s.substr(b, e - b + 1);
}
bool has_token(const std::string& list, const std::string& want) {  // comma-separated, case-insensitive
  std::stringstream ss(list);
  for (std::string item; std::getline(ss, item, ',');)
    if (lower(trim(item)) == lower(want)) return true;
  return false;
}

// RFC 6455 §5.2 server frame (never masked).
std::string ws_frame(std::uint8_t opcode, const std::string& payload) {
  std::string f;
  f.push_back(static_cast<char>(0x80 | opcode));
  const std::size_t n = payload.size();
  if (n < 126) {
    f.push_back(static_cast<char>(n));
  } else if (n < 65536) {
    f.push_back(static_cast<char>(126));
    f.push_back(static_cast<char>((n >> 8) & 0xFF));
    f.push_back(static_cast<char>(n & 0xFF));
  } else {
    f.push_back(static_cast<char>(127));
    for (int i = 7; i >= 0; --i) f.push_back(static_cast<char>((static_cast<std::uint64_t>(n) >> (8 * i)) & 0xFF));
  }
  f += payload;
  return f;
}

// Foxglove WebSocket protocol v1 binary message: opcode 0x01, u32 subscription id, u64 timestamp, payload.
std::string message_payload(std::uint32_t subscription, std::uint64_t time_ns, const std::string& data) {
  std::string p;
  p.reserve(13 + data.size());
  p.push_back('\x01');
  for (int i = 0; i < 4; ++i) p.push_back(static_cast<char>((subscription >> (8 * i)) & 0xFF));
  for (int i = 0; i < 8; ++i) p.push_back(static_cast<char>((time_ns >> (8 * i)) & 0xFF));
  p += data;
  return p;
}

constexpr std::size_t kMaxRequestBytes = 8192;      // an HTTP request head larger than this is refused
constexpr std::size_t kMaxClientFrame = 64 * 1024;  // a client message larger than this closes the session

struct Client {
  int fd = -1;
  bool websocket = false;
  bool closing = false;  // close after the queue is sent
  std::string in;        // received, not yet parsed
  std::deque<std::string> out;
  std::size_t out_offset = 0;  // sent bytes of out.front()
  std::size_t queued = 0;
  std::map<std::uint32_t, int> subscriptions;  // subscription id → Topic
  bool wants_map = false;
  bool wants_coverage = false;  // the coverage picture now (on subscription), then when it changes
  Clock::time_point full_since{};
  bool full = false;
  std::string peer;
};

std::string http_response(int code, const char* reason, const std::string& type, const std::string& body, bool head = false) {
  std::string r = "HTTP/1.1 " + std::to_string(code) + " " + reason + "\r\nContent-Type: " + type +
                  "\r\nContent-Length: " + std::to_string(body.size()) +
                  "\r\nCache-Control: no-store\r\nX-Content-Type-Options: nosniff\r\nConnection: close\r\n\r\n";
  if (!head) r += body;
  return r;
}

}  // namespace

bool is_loopback_address(const std::string& address) {
  if (address == "localhost" || address == "::1") return true;
  in_addr a{};
  if (inet_pton(AF_INET, address.c_str(), &a) == 1) return (ntohl(a.s_addr) >> 24) == 127;
  return false;
}

std::string websocket_accept(const std::string& key) {
  const auto digest = sha1(key + "258EAFA5-E914-47DA-95CA-C5AB0DC85B11");
  return base64(digest.data(), digest.size());
}

struct ViewServer::Impl {
  runtime::ViewPublisher& view;
  ViewServerConfig cfg;
  int listen_fd = -1;
  std::uint16_t port = 0;
  std::thread thread;
  std::atomic<bool> stop{false};
  std::vector<Client> clients;
  LogFromSnapshots log;
  std::uint64_t map_generation_sent = 0;
  std::uint64_t coverage_changes_sent = 0;
  Clock::time_point coverage_sent_at{};
  std::uint32_t session_counter = 0;
  mutable std::mutex stats_mutex;  // non-RT: the server thread vs stats() readers
  ViewServerStats st;

  Impl(runtime::ViewPublisher& v, ViewServerConfig c) : view(v), cfg(std::move(c)) {}

  std::string file_text(const std::string& path, bool& ok) const {
    std::ifstream f(path, std::ios::binary);
    ok = static_cast<bool>(f);
    return ok ? std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>()) : std::string();
  }

  void queue(Client& c, std::string bytes, bool droppable) {
    if (droppable && c.queued + bytes.size() > cfg.max_queue_bytes) {
      ++st.frames_dropped;
      if (!c.full) {
        c.full = true;
        c.full_since = Clock::now();
      }
      return;
    }
    if (droppable) ++st.frames_sent;
    c.queued += bytes.size();
    c.out.push_back(std::move(bytes));
  }
  void send_text(Client& c, const json& j) { queue(c, ws_frame(0x1, j.dump()), false); }
  void status(Client& c, int level, const std::string& message) {
    send_text(c, json{{"op", "status"}, {"level", level}, {"message", message}});
  }

  bool origin_allowed(const std::string& origin) const {
    const std::string p = ":" + std::to_string(port);
    if (origin == "http://127.0.0.1" + p || origin == "http://localhost" + p || origin == "http://" + cfg.bind + p) return true;
    return std::find(cfg.allowed_origins.begin(), cfg.allowed_origins.end(), origin) != cfg.allowed_origins.end();
  }

  void refuse(Client& c, int code, const char* reason, const std::string& why) {
    ++st.http_refused;
    queue(c, http_response(code, reason, "text/plain; charset=utf-8", why + "\n"), false);
    c.closing = true;
  }

  // One complete request head in c.in.
  void handle_http(Client& c, const std::string& head) {
    ++st.http_requests;
    std::istringstream in(head);
    std::string line;
    std::getline(in, line);
    std::istringstream rl(trim(line));
    std::string method, target, version;
    rl >> method >> target >> version;
    std::map<std::string, std::string> h;
    while (std::getline(in, line)) {
      const auto colon = line.find(':');
      if (colon == std::string::npos) continue;
      h[lower(trim(line.substr(0, colon)))] = trim(line.substr(colon + 1));
    }
    if (version.rfind("HTTP/1.", 0) != 0) return refuse(c, 400, "Bad Request", "not an HTTP/1.x request");
    // The one write: an operator request, when this daemon takes them (ViewServerConfig::requests).
    const bool request_post = method == "POST" && cfg.requests != nullptr && target.rfind("/api/request/", 0) == 0;
    if (method != "GET" && method != "HEAD" && !request_post)
      return refuse(c, 405, "Method Not Allowed",
                    "vf2d's viewer is read-only: " + method + " refused (GET only" +
                        (cfg.requests != nullptr ? std::string(", and POST /api/request/<name>)") : std::string(")")));
    if (h.count("origin") != 0 && !origin_allowed(h["origin"]))
      return refuse(c, 403, "Forbidden", "Origin '" + h["origin"] + "' refused: only this server's own page may connect");
    std::string path = target, query;
    if (const auto q = target.find('?'); q != std::string::npos) {
      path = target.substr(0, q);
      query = target.substr(q + 1);
    }
    if (!cfg.token.empty()) {
      bool ok = h["authorization"] == "Bearer " + cfg.token;
      std::stringstream qs(query);
      for (std::string kv; std::getline(qs, kv, '&');) ok = ok || kv == "token=" + cfg.token;
      if (!ok) return refuse(c, 401, "Unauthorized", "a token is required (?token=... or Authorization: Bearer ...)");
    }
    if (lower(h["upgrade"]) == "websocket") {
      if (path != "/" && path != "/ws") return refuse(c, 404, "Not Found", "no WebSocket endpoint at " + path);
      if (!has_token(h["connection"], "upgrade") || h["sec-websocket-version"] != "13" || h["sec-websocket-key"].empty())
        return refuse(c, 400, "Bad Request", "not a WebSocket version 13 handshake");
      if (!has_token(h["sec-websocket-protocol"], "foxglove.websocket.v1"))
        return refuse(c, 400, "Bad Request", "subprotocol foxglove.websocket.v1 required");
      if (clients_ws() >= cfg.max_clients) return refuse(c, 503, "Service Unavailable", "too many viewers");
      queue(c,
            "HTTP/1.1 101 Switching Protocols\r\nUpgrade: websocket\r\nConnection: Upgrade\r\nSec-WebSocket-Accept: " +
                websocket_accept(h["sec-websocket-key"]) + "\r\nSec-WebSocket-Protocol: foxglove.websocket.v1\r\n\r\n",
            false);
      c.websocket = true;
      ++st.clients_total;
      open_session(c);
      return;
    }
    if (request_post) {
      const std::string name = path.substr(std::string("/api/request/").size());
      runtime::Request r{};
      if (!runtime::parse_request(name, r))
        return refuse(c, 404, "Not Found", "no request '" + name + "' (reset, teleop, path, pause, resume, stop)");
      cfg.requests->post(r);
      ++st.operator_requests;
      json doc = state_document();
      doc["request"] = name;
      queue(c, http_response(202, "Accepted", "application/json", doc.dump() + "\n"), false);
      c.closing = true;
      return;
    }
    if (path == "/api/state") {
      queue(c, http_response(200, "OK", "application/json", state_document().dump() + "\n", method == "HEAD"), false);
      c.closing = true;
      return;
    }
    const bool head_only = method == "HEAD";
    static const std::map<std::string, std::pair<std::string, std::string>> kFiles = {
        {"/", {"index.html", "text/html; charset=utf-8"}},
        {"/index.html", {"index.html", "text/html; charset=utf-8"}},
        {"/app.js", {"app.js", "text/javascript; charset=utf-8"}},
        {"/style.css", {"style.css", "text/css; charset=utf-8"}},
    };
    bool ok = false;
    std::string body, type;
    // three.js, served from Debian's libjs-three (the site has no internet): the module and the orbit
    // controls, which import it as ../../../build/three.module.js (the same URL, one module instance).
    if (path == "/three/build/three.module.js" || path == "/three/examples/jsm/controls/OrbitControls.js") {
      const std::string file = cfg.three_dir + path.substr(6);
      body = file_text(file, ok);
      type = "text/javascript; charset=utf-8";
      if (!ok) return refuse(c, 500, "Internal Server Error", "three.js not found at " + file + " (Debian package libjs-three)");
    } else if (const auto f = kFiles.find(path); f != kFiles.end()) {
      body = file_text(cfg.web_dir + "/" + f->second.first, ok);
      type = f->second.second;
      if (!ok) return refuse(c, 500, "Internal Server Error", "the page's file " + cfg.web_dir + "/" + f->second.first + " is missing");
    } else {
      return refuse(c, 404, "Not Found", "nothing at " + path);
    }
    queue(c, http_response(200, "OK", type, body, head_only), false);
    c.closing = true;
  }

  // The supervisor's state and what Teleop/PathFollow need, from the newest snapshot ("unknown" before the
  // first tick): what `GET /api/state` and a request's reply say.
  json state_document() const {
    runtime::ViewSnapshot s;
    if (view.published() == 0 || !view.latest(s))
      return json{{"state", "unknown"}, {"reason", "no control tick yet"}, {"requests_accepted", cfg.requests != nullptr}};
    return json{{"state", to_string(static_cast<SafetyState>(s.state))},
                {"reason", to_string(static_cast<SafetyReason>(s.reason))},
                {"tick", s.tick},
                {"time_ns", s.time_ns},
                {"enable_held", s.enable_held},
                {"estop_ok", s.estop_ok},
                {"heartbeat_ok", s.heartbeat_ok},
                {"haptic_ok", s.haptic_ok},
                {"robot_link_ok", s.robot_link_ok},
                {"drive_enable", s.drive_enable},
                {"motion", s.motion},
                {"robot_commands", s.robot_commands},
                {"requests_accepted", cfg.requests != nullptr}};
  }

  std::size_t clients_ws() const {
    return static_cast<std::size_t>(std::count_if(clients.begin(), clients.end(), [](const Client& k) { return k.websocket; }));
  }

  void open_session(Client& c) {
    send_text(c, json{{"op", "serverInfo"},
                      {"name", "vf2d"},
                      {"capabilities", json::array()},  // read-only: no clientPublish, services, parameters
                      {"supportedEncodings", json::array()},
                      {"metadata", {{"board", "vf2"}, {"read_only", "true"}}},
                      {"sessionId", "vf2d-" + std::to_string(++session_counter)}});
    json chans = json::array();
    for (const ChannelInfo& ch : channels())
      chans.push_back({{"id", static_cast<int>(ch.topic) + 1},
                       {"topic", ch.name},
                       {"encoding", "json"},
                       {"schemaName", ch.schema_name},
                       {"schema", ch.schema},
                       {"schemaEncoding", "jsonschema"}});
    send_text(c, json{{"op", "advertise"}, {"channels", chans}});
  }

  void handle_text(Client& c, const std::string& text) {
    json j = json::parse(text, nullptr, false);
    if (j.is_discarded() || !j.is_object() || !j.contains("op") || !j["op"].is_string())
      return status(c, 2, "not a Foxglove WebSocket protocol message (a JSON object with \"op\" expected)");
    const std::string op = j["op"];
    if (op == "subscribe" && j.contains("subscriptions") && j["subscriptions"].is_array()) {
      for (const auto& s : j["subscriptions"]) {
        if (!s.is_object() || !s.contains("id") || !s.contains("channelId") || !s["id"].is_number_unsigned() ||
            !s["channelId"].is_number_integer()) {
          status(c, 2, "subscribe: each subscription needs an unsigned \"id\" and a \"channelId\"");
          continue;
        }
        const int channel = s["channelId"].get<int>() - 1;
        if (channel < 0 || channel >= kTopicCount) {
          status(c, 2, "subscribe: no channel " + s["channelId"].dump());
          continue;
        }
        c.subscriptions[s["id"].get<std::uint32_t>()] = channel;
        if (channel == static_cast<int>(Topic::Map)) c.wants_map = true;  // the map now, then on every swap
        if (channel == static_cast<int>(Topic::Coverage)) c.wants_coverage = true;
      }
      return;
    }
    if (op == "unsubscribe" && j.contains("subscriptionIds") && j["subscriptionIds"].is_array()) {
      for (const auto& id : j["subscriptionIds"])
        if (id.is_number_unsigned()) c.subscriptions.erase(id.get<std::uint32_t>());
      return;
    }
    // Everything else would write: advertise/publish, services, parameters, assets. vf2d is read-only.
    status(c, 2, "vf2d is read-only: '" + op + "' refused");
  }

  // Parses complete frames of c.in. false = close the session.
  bool handle_frames(Client& c) {
    while (c.in.size() >= 2) {
      const auto* b = reinterpret_cast<const unsigned char*>(c.in.data());
      const bool fin = (b[0] & 0x80) != 0;
      const int opcode = b[0] & 0x0F;
      const bool masked = (b[1] & 0x80) != 0;
      std::uint64_t len = b[1] & 0x7F;
      std::size_t pos = 2;
      if (len == 126) {
        if (c.in.size() < 4) return true;
        len = (std::uint64_t{b[2]} << 8) | b[3];
        pos = 4;
      } else if (len == 127) {
        if (c.in.size() < 10) return true;
        len = 0;
        for (int i = 0; i < 8; ++i) len = (len << 8) | b[2 + i];
        pos = 10;
      }
      if (!masked || len > kMaxClientFrame || !fin) {  // RFC 6455 §5.1: client frames are masked
        queue(c, ws_frame(0x8, std::string("\x03\xEA", 2) + (masked ? "message too large or fragmented" : "unmasked frame")), false);
        c.closing = true;
        return true;
      }
      if (c.in.size() < pos + 4 + len) return true;
      const unsigned char* mask = b + pos;
      std::string payload(c.in.data() + pos + 4, static_cast<std::size_t>(len));
      for (std::size_t i = 0; i < payload.size(); ++i) payload[i] = static_cast<char>(payload[i] ^ static_cast<char>(mask[i % 4]));
      c.in.erase(0, pos + 4 + static_cast<std::size_t>(len));
      switch (opcode) {
        case 0x1: handle_text(c, payload); break;
        case 0x2: status(c, 2, "vf2d is read-only: client binary messages (publish) refused"); break;
        case 0x8:
          queue(c, ws_frame(0x8, payload.substr(0, 2)), false);
          c.closing = true;
          return true;
        case 0x9: queue(c, ws_frame(0xA, payload), false); break;
        case 0xA: break;
        default:
          queue(c, ws_frame(0x8, std::string("\x03\xEA", 2) + "unknown opcode"), false);
          c.closing = true;
          return true;
      }
    }
    return true;
  }

  void accept_clients() {
    for (;;) {
      sockaddr_storage addr{};
      socklen_t len = sizeof addr;
      const int fd = ::accept4(listen_fd, reinterpret_cast<sockaddr*>(&addr), &len, SOCK_NONBLOCK | SOCK_CLOEXEC);
      if (fd < 0) return;
      if (clients.size() >= cfg.max_clients * 2) {
        ::close(fd);
        continue;
      }
      const int one = 1;
      (void)setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
      // A fixed kernel send buffer (no autotuning to megabytes): with the bounded queue, the memory a
      // client that never reads can hold is max_queue_bytes + this.
      const int sndbuf = 256 * 1024;
      (void)setsockopt(fd, SOL_SOCKET, SO_SNDBUF, &sndbuf, sizeof sndbuf);
      Client c;
      c.fd = fd;
      clients.push_back(std::move(c));
    }
  }

  // Reads what the socket has. false = the peer closed or failed.
  bool read_client(Client& c) {
    char buf[16384];
    for (;;) {
      const ssize_t n = ::recv(c.fd, buf, sizeof buf, 0);
      if (n > 0) {
        c.in.append(buf, static_cast<std::size_t>(n));
        if (!c.websocket && c.in.size() > kMaxRequestBytes) {
          refuse(c, 431, "Request Header Fields Too Large", "request head over 8 KiB");
          c.in.clear();
          return true;
        }
        if (c.in.size() > 4 * kMaxClientFrame) return false;
        continue;
      }
      if (n == 0) return false;
      return errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR;
    }
  }

  // Sends what the socket takes. false = failed.
  bool write_client(Client& c) {
    while (!c.out.empty()) {
      const std::string& f = c.out.front();
      const ssize_t n = ::send(c.fd, f.data() + c.out_offset, f.size() - c.out_offset, MSG_NOSIGNAL);
      if (n < 0) return errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR;
      c.out_offset += static_cast<std::size_t>(n);
      if (c.out_offset == f.size()) {
        c.queued -= f.size();
        c.out.pop_front();
        c.out_offset = 0;
        c.full = false;
      }
    }
    return true;
  }

  void sample() {
    runtime::ViewSnapshot s;
    if (view.published() == 0 || !view.latest(s)) return;  // no tick yet: nothing to show (not a Boot at t = 0)
    ++st.samples;
    const auto t = static_cast<std::uint64_t>(s.time_ns < 0 ? 0 : s.time_ns);
    std::string rendered[kTopicCount];
    bool done[kTopicCount] = {};
    const auto lines = log.next(s);
    const bool new_map = s.map_generation != map_generation_sent;
    std::string map_json;
    // The coverage picture (every voxel's status and the restricted points, 16 B a point): when it changed,
    // at most every 0.5 s (it changes most ticks while blasting), and to a new subscriber at once.
    const auto now = Clock::now();
    const bool coverage_due = view.coverage_changes() != coverage_changes_sent && now - coverage_sent_at >= std::chrono::milliseconds(500);
    std::string coverage_json;
    std::uint64_t coverage_changes_now = coverage_changes_sent;
    for (Client& c : clients) {
      if (!c.websocket || c.closing) continue;
      for (const auto& [sub, topic] : c.subscriptions) {
        if (topic == static_cast<int>(Topic::Log)) {
          for (const auto& l : lines) queue(c, ws_frame(0x2, message_payload(sub, t, render_log(s.time_ns, l.level, l.message))), true);
          continue;
        }
        if (topic == static_cast<int>(Topic::Map)) {
          // The map is larger than the stream's queue allows (1.1 MB for the thesis's 92,841 points): it
          // goes out whole once the queue is at most half full, else at a later sample. Bounded: the queue
          // never holds more than its limit plus one map.
          if (!(c.wants_map || new_map)) continue;
          c.wants_map = true;
          if (c.queued > cfg.max_queue_bytes / 2) continue;
          if (map_json.empty()) map_json = render_map(view.map(), s.time_ns);
          queue(c, ws_frame(0x2, message_payload(sub, t, map_json)), false);
          ++st.frames_sent;
          c.wants_map = false;
          continue;
        }
        if (topic == static_cast<int>(Topic::Coverage)) {
          if (!(c.wants_coverage || coverage_due)) continue;
          c.wants_coverage = true;
          if (c.queued > cfg.max_queue_bytes / 2) continue;  // as the map: whole, when the queue has room
          if (coverage_json.empty()) {
            const runtime::ViewCoverage cov = view.coverage();
            coverage_changes_now = cov.changes;
            coverage_json = render_coverage(cov, s.time_ns);
          }
          queue(c, ws_frame(0x2, message_payload(sub, t, coverage_json)), false);
          ++st.frames_sent;
          c.wants_coverage = false;
          continue;
        }
        if (!done[topic]) {
          rendered[topic] = render(static_cast<Topic>(topic), s);
          done[topic] = true;
        }
        queue(c, ws_frame(0x2, message_payload(sub, t, rendered[topic])), true);
      }
    }
    map_generation_sent = s.map_generation;
    if (coverage_due) {
      coverage_changes_sent = coverage_json.empty() ? view.coverage_changes() : coverage_changes_now;
      coverage_sent_at = now;
    }
  }

  void loop() {
    const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / cfg.rate_hz));
    auto next_sample = Clock::now();
    while (!stop.load(std::memory_order_relaxed)) {
      std::vector<pollfd> fds;
      fds.push_back({listen_fd, POLLIN, 0});
      for (const Client& c : clients) fds.push_back({c.fd, static_cast<short>(POLLIN | (c.out.empty() ? 0 : POLLOUT)), 0});
      const auto wait = std::chrono::duration_cast<std::chrono::milliseconds>(next_sample - Clock::now()).count();
      (void)::poll(fds.data(), fds.size(), static_cast<int>(std::clamp<long long>(wait, 0, 50)));
      std::lock_guard<std::mutex> lock(stats_mutex);
      if ((fds[0].revents & POLLIN) != 0) accept_clients();
      for (std::size_t i = 0; i + 1 < fds.size() && i < clients.size(); ++i) {
        Client& c = clients[i];
        bool alive = true;
        if ((fds[i + 1].revents & (POLLIN | POLLHUP | POLLERR)) != 0) alive = read_client(c);
        if (alive && !c.closing) {
          if (c.websocket) {
            alive = handle_frames(c);
          } else if (const auto end = c.in.find("\r\n\r\n"); end != std::string::npos) {
            const std::string head = c.in.substr(0, end + 2);
            c.in.erase(0, end + 4);
            handle_http(c, head);
          }
        }
        if (alive) alive = write_client(c);
        if (alive && c.closing && c.out.empty()) alive = false;
        if (alive && c.full && Clock::now() - c.full_since > std::chrono::duration<double>(cfg.drop_client_after_s)) {
          ++st.clients_dropped;  // too slow for this long: its queue would only grow stale
          alive = false;
        }
        if (!alive) {
          ::close(c.fd);
          c.fd = -1;
        }
      }
      clients.erase(std::remove_if(clients.begin(), clients.end(), [](const Client& c) { return c.fd < 0; }), clients.end());
      if (Clock::now() >= next_sample) {
        sample();
        next_sample += period;
        if (next_sample < Clock::now()) next_sample = Clock::now() + period;  // never a burst to catch up
      }
      st.clients_connected = clients_ws();
      std::uint64_t q = 0;
      for (const Client& c : clients) q += c.queued;
      st.queued_bytes = q;
    }
    for (Client& c : clients) ::close(c.fd);
    clients.clear();
  }
};

ViewServer::ViewServer(runtime::ViewPublisher& view, ViewServerConfig config)
    : impl_(std::make_unique<Impl>(view, std::move(config))) {
  // The source tree's page when it is there (a build), else the installed one (the .deb: /usr/share/vf2/web).
  if (impl_->cfg.web_dir.empty())
    impl_->cfg.web_dir = std::filesystem::is_directory(VF2_VIEWER_WEB_DIR) ? VF2_VIEWER_WEB_DIR : VF2_VIEWER_INSTALLED_WEB_DIR;
}

ViewServer::~ViewServer() { stop(); }

bool ViewServer::start(std::string& error) {
  Impl& m = *impl_;
  if (!is_loopback_address(m.cfg.bind) && m.cfg.token.empty()) {
    error = "the viewer may listen on " + m.cfg.bind + " only with a token ([viewer] token or --view-token): it binds 127.0.0.1 otherwise";
    return false;
  }
  if (!(m.cfg.rate_hz > 0.0 && m.cfg.rate_hz <= 1000.0)) {
    error = "viewer rate " + std::to_string(m.cfg.rate_hz) + " Hz is out of range (0, 1000]";
    return false;
  }
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  hints.ai_flags = AI_NUMERICSERV;
  addrinfo* res = nullptr;
  const std::string port_text = std::to_string(m.cfg.port);
  if (const int rc = getaddrinfo(m.cfg.bind.c_str(), port_text.c_str(), &hints, &res); rc != 0) {
    error = "viewer address " + m.cfg.bind + ": " + gai_strerror(rc);
    return false;
  }
  const int fd = ::socket(res->ai_family, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  const int one = 1;
  if (fd >= 0) (void)setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  if (fd < 0 || ::bind(fd, res->ai_addr, res->ai_addrlen) != 0 || ::listen(fd, 16) != 0) {
    error = "cannot listen on " + m.cfg.bind + ":" + port_text + ": " + std::strerror(errno);
    if (fd >= 0) ::close(fd);
    freeaddrinfo(res);
    return false;
  }
  freeaddrinfo(res);
  sockaddr_storage bound{};
  socklen_t len = sizeof bound;
  (void)getsockname(fd, reinterpret_cast<sockaddr*>(&bound), &len);
  port_ = ntohs(bound.ss_family == AF_INET6 ? reinterpret_cast<sockaddr_in6*>(&bound)->sin6_port
                                            : reinterpret_cast<sockaddr_in*>(&bound)->sin_port);
  m.listen_fd = fd;
  m.port = port_;
  m.stop.store(false);
  m.thread = std::thread([&m] {
    std::string pin_error;
    if (!pin_current_thread(m.cfg.cpu, pin_error)) std::fprintf(stderr, "vf2 viewer: %s (the server runs unpinned)\n", pin_error.c_str());
    m.loop();
  });
  return true;
}

bool pin_current_thread(int cpu, std::string& error) {
  if (cpu < 0) return true;
  const int rc = rtos::posix_rt_system().set_affinity(cpu);  // the same call the real-time threads use
  if (rc != 0) error = "cannot pin the thread to cpu " + std::to_string(cpu) + ": " + std::strerror(rc);
  return rc == 0;
}

void ViewServer::stop() {
  if (!impl_ || impl_->listen_fd < 0) return;
  impl_->stop.store(true);
  if (impl_->thread.joinable()) impl_->thread.join();
  ::close(impl_->listen_fd);
  impl_->listen_fd = -1;
}

std::string ViewServer::url() const {
  const std::string host = impl_->cfg.bind.find(':') != std::string::npos ? "[" + impl_->cfg.bind + "]" : impl_->cfg.bind;
  return "http://" + host + ":" + std::to_string(port_) + "/" + (impl_->cfg.token.empty() ? "" : "?token=" + impl_->cfg.token);
}

ViewServerStats ViewServer::stats() const {
  std::lock_guard<std::mutex> lock(impl_->stats_mutex);
  return impl_->st;
}

}  // namespace vf2::viewer
