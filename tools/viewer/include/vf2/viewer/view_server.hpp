#pragma once
// The viewer server: one non-real-time thread serving, on one TCP port, the operator's page over HTTP
// (GET, and POST only for the operator's requests below) and the Foxglove WebSocket protocol v1 (subprotocol foxglove.websocket.v1) over RFC 6455.
// Written over POSIX sockets rather than with libwebsockets (Debian: libwebsockets-dev) because the
// server side of RFC 6455 that a read-only server needs is small (handshake, framing, ping/close), and it
// keeps every limit here: the bounded send queue per client, the Origin and token checks, the refusal of
// everything that is not a read.
//
// Protocol: serverInfo, then advertise (channels() with jsonschema schemas); the client subscribes /
// unsubscribes; messages go out as binary frames [0x01, u32 subscription id, u64 timestamp ns, JSON],
// little-endian. The snapshot is sampled at `rate_hz` (one rendering shared by all clients), the map on
// subscription and on every map swap.
//
// Security: read-only (no client advertise/publish/services/parameters: each is answered with a status
// error and ignored); binds 127.0.0.1 unless configured, and any other address needs a token (given as
// ?token= in the URL or "Authorization: Bearer"); an HTTP request with an Origin header that is not this
// server's own (http://127.0.0.1:PORT, http://localhost:PORT, http://BIND:PORT) or a configured one is
// refused with 403.
//
// Operator requests (the one place they arrive from outside the daemon; the page and `vf2ctl session` both use
// it): `GET /api/state` answers the supervisor's state and what it needs, as the last snapshot shows them (JSON);
// with `requests` set (the bridge PC's vf2d), `POST /api/request/<reset|teleop|path|pause|resume|stop>` posts
// the request into that mailbox (202) for the board to hand to the control task. Without it every POST is
// refused (405): the viewer stays read-only. The Origin and token checks above apply to both, so another
// page in the operator's browser cannot post (a cross-site POST carries its Origin: 403). A request only
// asks: the supervisor still needs the dead-man held for Teleop and PathFollow.
#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "vf2/runtime/view_snapshot.hpp"

namespace vf2::runtime {
class OperatorRequests;  // vf2/runtime/operator_requests.hpp
}

namespace vf2::viewer {

struct ViewServerConfig {
  std::string bind = "127.0.0.1";
  std::uint16_t port = 0;              // 0: the system picks one (tests); port() tells which
  std::string token;                   // required when bind is not a loopback address
  std::vector<std::string> allowed_origins;  // beyond the server's own
  double rate_hz = 30.0;               // snapshot messages per second per client
  std::size_t max_queue_bytes = 8u << 20;  // per client; a frame that does not fit is dropped (counted)
  double drop_client_after_s = 5.0;    // a client whose queue stays full this long is disconnected
  std::size_t max_clients = 16;
  std::string web_dir;                 // the page (index.html, app.js, style.css); "" = the built-in default
  std::string three_dir = "/usr/share/javascript/three";  // Debian libjs-three (r111): build/ and examples/jsm/
  // Pin the server thread to this CPU, away from the control thread's (as on the bridge PC: the control
  // thread on its own core, the viewer and the recorder on another); -1 = no affinity request.
  int cpu = -1;
  // Where `POST /api/request/<name>` goes (see above); nullptr = read-only, every POST refused.
  runtime::OperatorRequests* requests = nullptr;
};

struct ViewServerStats {
  std::uint64_t clients_connected = 0;   // now
  std::uint64_t clients_total = 0;       // WebSocket sessions opened so far
  std::uint64_t clients_dropped = 0;     // disconnected for being too slow
  std::uint64_t frames_sent = 0;         // message frames queued to clients
  std::uint64_t frames_dropped = 0;      // message frames a full queue refused
  std::uint64_t http_requests = 0, http_refused = 0;
  std::uint64_t operator_requests = 0;   // POST /api/request/<name> accepted
  std::uint64_t queued_bytes = 0;        // all clients' send queues now
  std::uint64_t samples = 0;             // snapshots taken
};

class ViewServer {
 public:
  explicit ViewServer(runtime::ViewPublisher& view, ViewServerConfig config = {});
  ~ViewServer();
  ViewServer(const ViewServer&) = delete;
  ViewServer& operator=(const ViewServer&) = delete;

  // Checks the configuration, binds and listens, starts the thread. false with `error` saying what
  // (e.g. "--view-bind 0.0.0.0 needs a token", "cannot bind 127.0.0.1:8080: Address already in use").
  bool start(std::string& error);
  void stop();
  [[nodiscard]] std::uint16_t port() const { return port_; }
  [[nodiscard]] std::string url() const;
  [[nodiscard]] ViewServerStats stats() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::uint16_t port_ = 0;
};

// Pins the calling thread to `cpu` (-1: nothing asked, true). false with `error` naming the CPU and why.
bool pin_current_thread(int cpu, std::string& error);

// True for 127.0.0.0/8, ::1 and "localhost".
[[nodiscard]] bool is_loopback_address(const std::string& address);
// The Sec-WebSocket-Accept value of RFC 6455 §4.2.2 for a client's Sec-WebSocket-Key.
[[nodiscard]] std::string websocket_accept(const std::string& key);

}  // namespace vf2::viewer
