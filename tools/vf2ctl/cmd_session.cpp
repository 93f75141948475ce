// vf2ctl session --url URL [--token T] [--timeout-s S] [--json] REQUEST
// The operator's requests to a running vf2d without a browser: the same endpoints the operator's page uses on
// vf2d's viewer port (tools/viewer/README.md, "Operator requests"): `POST /api/request/<name>` asks, `GET
// /api/state` tells. REQUEST is `state` (print it), or reset | teleop | path | pause | resume | stop: posted, then
// the state is watched until the request's state is reached or --timeout-s passes, the request asked again every
// 250 ms meanwhile (not pause and stop, which act at once) (reset: Ready; teleop: Teleop;
// path: PathFollow; pause: Hold; resume: Teleop or PathFollow; stop: EStopLatched, after the category 1 stop).
// A request only asks: Teleop and PathFollow need the dead-man held (the Falcon's grip button and the safety
// node's enable switch); when the state does not come, the command says what the supervisor saw.
// Exit 0 the state reached (or printed), 1 not reached / the daemon refused or is unreachable, 2 usage.
#include <netdb.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <memory>
#include <optional>
#include <string>
#include <thread>

#include "command_registry.hpp"
#include "vf2/runtime/operator_requests.hpp"
#include "vf2/tools/json_out.hpp"

namespace vf2ctl {
namespace {

using vf2::tools::Json;

struct Url {
  std::string host, port, token;
};

// http://HOST:PORT/[?token=T] (what vf2d prints as "operator view at …"); nullopt when it is not that.
std::optional<Url> parse_url(const std::string& text, std::string& why) {
  const std::string scheme = "http://";
  if (text.rfind(scheme, 0) != 0) {
    why = "only http:// URLs (vf2d's viewer port), e.g. http://127.0.0.1:8080/";
    return std::nullopt;
  }
  std::string rest = text.substr(scheme.size());
  Url u;
  if (const auto q = rest.find("?token="); q != std::string::npos) {
    u.token = rest.substr(q + 7);
    rest = rest.substr(0, q);
  }
  if (const auto slash = rest.find('/'); slash != std::string::npos) rest = rest.substr(0, slash);
  const auto colon = rest.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == rest.size()) {
    why = "no HOST:PORT in '" + text + "'";
    return std::nullopt;
  }
  u.host = rest.substr(0, colon);
  u.port = rest.substr(colon + 1);
  return u;
}

struct Reply {
  int status = 0;  // 0 = no reply
  std::string body;
  std::string error;
};

// One HTTP/1.1 request; the server closes the connection after its reply.
Reply http(const Url& u, const std::string& method, const std::string& path, double timeout_s) {
  Reply r;
  addrinfo hints{};
  hints.ai_socktype = SOCK_STREAM;
  addrinfo* found = nullptr;
  if (const int rc = ::getaddrinfo(u.host.c_str(), u.port.c_str(), &hints, &found); rc != 0) {
    r.error = "cannot resolve " + u.host + ":" + u.port + ": " + ::gai_strerror(rc);
    return r;
  }
  const std::unique_ptr<addrinfo, void (*)(addrinfo*)> guard(found, ::freeaddrinfo);
  int fd = -1;
  for (addrinfo* a = found; a != nullptr && fd < 0; a = a->ai_next) {
    fd = ::socket(a->ai_family, a->ai_socktype | SOCK_CLOEXEC, a->ai_protocol);
    if (fd >= 0 && ::connect(fd, a->ai_addr, a->ai_addrlen) != 0) {
      r.error = std::strerror(errno);
      ::close(fd);
      fd = -1;
    }
  }
  if (fd < 0) {
    r.error = "cannot connect to " + u.host + ":" + u.port + ": " + r.error + " (is vf2d running with its viewer port on?)";
    return r;
  }
  std::string req = method + " " + path + " HTTP/1.1\r\nHost: " + u.host + ":" + u.port + "\r\n";
  if (!u.token.empty()) req += "Authorization: Bearer " + u.token + "\r\n";
  req += "Content-Length: 0\r\nConnection: close\r\n\r\n";
  if (::send(fd, req.data(), req.size(), MSG_NOSIGNAL) != static_cast<ssize_t>(req.size())) {
    r.error = std::string("sending the request failed: ") + std::strerror(errno);
    ::close(fd);
    return r;
  }
  std::string in;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  char buf[4096];
  while (std::chrono::steady_clock::now() < deadline) {
    pollfd p{fd, POLLIN, 0};
    if (::poll(&p, 1, 100) <= 0) continue;
    const ssize_t n = ::recv(fd, buf, sizeof buf, 0);
    if (n <= 0) break;
    in.append(buf, static_cast<std::size_t>(n));
  }
  ::close(fd);
  const auto end = in.find("\r\n\r\n");
  if (in.rfind("HTTP/1.", 0) != 0 || end == std::string::npos || in.size() < 12) {
    r.error = "no HTTP reply from " + u.host + ":" + u.port;
    return r;
  }
  r.status = std::atoi(in.c_str() + 9);
  r.body = in.substr(end + 4);
  while (!r.body.empty() && (r.body.back() == '\n' || r.body.back() == '\r')) r.body.pop_back();
  return r;
}

std::optional<Json> get_state(const Url& u, std::string& why) {
  const Reply r = http(u, "GET", "/api/state", 2.0);
  if (r.status != 200) {
    why = r.status == 0 ? r.error : "GET /api/state: " + std::to_string(r.status) + " " + r.body;
    return std::nullopt;
  }
  Json j = Json::parse(r.body, nullptr, false);
  if (j.is_discarded() || !j.is_object() || !j.contains("state")) {
    why = "GET /api/state: not the state document: " + r.body.substr(0, 200);
    return std::nullopt;
  }
  return j;
}

// Whether `state` is where `request` leads (the supervisor's transitions, core/src/supervisor.cpp).
bool reached(const std::string& request, const std::string& state) {
  if (request == "teleop") return state == "Teleop";
  if (request == "path") return state == "PathFollow";
  if (request == "pause") return state == "Hold";
  if (request == "resume") return state == "Teleop" || state == "PathFollow";
  if (request == "stop") return state == "EStopLatched" || state == "Fault";  // a category 1 stop, then latched
  // A reset leads through Configured and Homing to Ready once the Falcon is homed: Ready is what the operator
  // waits for (still Homing at the timeout: home the Falcon, `vf2ctl falcon home`).
  if (request == "reset") return state == "Ready";
  return false;
}

std::string yes_no(const Json& j, const char* key) {
  if (!j.contains(key) || !j[key].is_boolean()) return "unknown";
  return j[key].get<bool>() ? "yes" : "no";
}

// What the supervisor needs, as it saw it: the reason a request was not granted.
std::string conditions(const Json& s) {
  return "dead-man held " + yes_no(s, "enable_held") + " (grip button and the safety node's enable switch), e-stop chain ok " +
         yes_no(s, "estop_ok") + ", node heartbeat " + yes_no(s, "heartbeat_ok") + ", Falcon ok " + yes_no(s, "haptic_ok") +
         ", robot link ok " + yes_no(s, "robot_link_ok");
}

int run_session(const std::string& url_text, const std::string& token, const std::string& request, double timeout_s, bool json) {
  std::string why;
  auto url = parse_url(url_text, why);
  if (!url) {
    std::fprintf(stderr, "vf2ctl session: --url %s: %s\n", url_text.c_str(), why.c_str());
    return kExitUsage;
  }
  if (!token.empty()) url->token = token;
  vf2::runtime::Request parsed{};
  if (request != "state" && !vf2::runtime::parse_request(request, parsed)) {
    std::fprintf(stderr, "vf2ctl session: '%s' is not a request (state, reset, teleop, path, pause, resume, stop)\n", request.c_str());
    return kExitUsage;
  }
  const auto before = get_state(*url, why);
  if (!before) {
    std::fprintf(stderr, "vf2ctl session: %s\n", why.c_str());
    return kExitFailed;
  }
  const std::string from = (*before)["state"].get<std::string>();
  if (request == "state") {
    if (json) std::printf("%s\n", vf2::tools::json_text(*before).c_str());
    else std::printf("state %s (%s); %s\n", from.c_str(), before->value("reason", "").c_str(), conditions(*before).c_str());
    return kExitOk;
  }
  const auto t0 = std::chrono::steady_clock::now();
  const Reply posted = http(*url, "POST", "/api/request/" + request, 2.0);
  if (posted.status != 202) {
    std::fprintf(stderr, "vf2ctl session: POST /api/request/%s: %s\n", request.c_str(),
                 posted.status == 0 ? posted.error.c_str() : (std::to_string(posted.status) + " " + posted.body).c_str());
    return kExitFailed;
  }
  Json last = *before;
  bool ok = reached(request, from) && request != "stop" && request != "reset";  // those two act from any state
  // The supervisor drops a request it cannot grant in that tick: reset, teleop, path and resume are asked again
  // every 250 ms until their state comes or the timeout passes (the dead-man pressed a moment later, a device back
  // from a short loss); pause and stop act in any state and are asked once.
  const bool repeat = request != "stop" && request != "pause";
  auto next_post = t0 + std::chrono::milliseconds(250);
  while (!ok && std::chrono::steady_clock::now() - t0 < std::chrono::duration<double>(timeout_s)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    const auto s = get_state(*url, why);
    if (!s) continue;
    last = *s;
    ok = reached(request, last["state"].get<std::string>());
    if (!ok && repeat && std::chrono::steady_clock::now() >= next_post) {
      (void)http(*url, "POST", "/api/request/" + request, 2.0);
      next_post = std::chrono::steady_clock::now() + std::chrono::milliseconds(250);
    }
  }
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const std::string to = last["state"].get<std::string>();
  if (json) {
    Json doc;
    doc["request"] = request;
    doc["from"] = from;
    doc["state"] = to;
    doc["reason"] = last.value("reason", "");
    doc["reached"] = ok;
    doc["seconds"] = vf2::tools::rounded(took, 3);
    doc["supervisor_saw"] = last;
    std::printf("%s\n", vf2::tools::json_text(doc).c_str());
  } else if (ok) {
    std::printf("%s: %s -> %s (%s) in %.2f s\n", request.c_str(), from.c_str(), to.c_str(), last.value("reason", "").c_str(), took);
  } else {
    std::printf("%s: NOT granted: still %s (%s) after %.1f s; %s\n", request.c_str(), to.c_str(), last.value("reason", "").c_str(),
                timeout_s, conditions(last).c_str());
  }
  return ok ? kExitOk : kExitFailed;
}

const Registrar session_registrar([](CLI::App& app, int& exit_code) {
  CLI::App* c = app.add_subcommand("session", "the operator's requests to a running vf2d (its viewer port): state, reset, "
                                              "teleop, path, pause, resume, stop");
  auto url = std::make_shared<std::string>("http://127.0.0.1:8080/");
  auto token = std::make_shared<std::string>();
  auto request = std::make_shared<std::string>();
  auto timeout = std::make_shared<double>(5.0);
  auto json = std::make_shared<bool>(false);
  c->add_option("--url", *url, "the daemon's operator view, as vf2d prints it (default http://127.0.0.1:8080/)");
  c->add_option("--token", *token, "the viewer's token ([viewer] token), when it has one");
  c->add_option("--timeout-s", *timeout, "how long to wait for the request's state")->check(CLI::Range(0.1, 600.0));
  c->add_flag("--json", *json, "print a JSON document");
  c->add_option("request", *request, "state | reset | teleop | path | pause | resume | stop")->required();
  c->callback([=, &exit_code] { exit_code = run_session(*url, *token, *request, *timeout, *json); });
});

}  // namespace
}  // namespace vf2ctl
