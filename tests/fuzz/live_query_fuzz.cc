// The live view's HTTP server (ground_station/live_view: its routes, on Debian's
// cpp-httplib) fed one raw request, as a browser or anything else on the port
// may send it: any method, target, query string and headers. The run it shows
// has ended (its streams end at once), so every request is answered in full.
//
// What must hold:
//   - no fault, no hang; the answer is an HTTP status line;
//   - nothing but GET of /, /state and /events succeeds (the page takes no input);
//   - /events with a for_s that is not a number of seconds in (0, 3600] is a 400 (the for_s
//     as httplib parsed it: recorded before routing).

// The station's header (Eigen) before httplib.h, which brings glibc's <resolv.h>: its macro
// _res would rename a parameter of Eigen's (ground_station/live_view.cc has the same order).
// clang-format off
#include "live_view.h"
#include <httplib.h>
// clang-format on

#include <cctype>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "invariant.h"

namespace {

[[noreturn]] void Bug(const std::string& what) { wildfire::fuzz::Broken("live_query_fuzz", what); }

// One request in, the answer out: a stream over the input's bytes.
class Bytes final : public httplib::Stream {
 public:
  explicit Bytes(std::string in) : in_(std::move(in)) {}
  bool is_readable() const override { return true; }
  bool is_writable() const override { return true; }
  ssize_t read(char* ptr, size_t size) override {
    const size_t n = std::min(size, in_.size() - at_);
    std::memcpy(ptr, in_.data() + at_, n);
    at_ += n;
    return static_cast<ssize_t>(n);
  }
  ssize_t write(const char* ptr, size_t size) override {
    out_.append(ptr, size);
    return static_cast<ssize_t>(size);
  }
  void get_remote_ip_and_port(std::string& ip, int& port) const override {
    ip = "127.0.0.1";
    port = 40000;
  }
  void get_local_ip_and_port(std::string& ip, int& port) const override {
    ip = "127.0.0.1";
    port = 8080;
  }
  socket_t socket() const override { return -1; }
  const std::string& out() const { return out_; }

 private:
  std::string in_, out_;
  size_t at_ = 0;
};

// What the server parsed of the last request, before routing it.
struct Seen {
  std::string path, for_s;
  bool has_for_s = false;
} seen;

class Server final : public httplib::Server {
 public:
  std::string Answer(const std::string& request) {
    Bytes s(request);
    bool closed = false;
    process_request(s, true, closed, nullptr);
    return s.out();
  }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static wildfire::LiveState* live = [] {
    auto* l = new wildfire::LiveState;
    l->Publish("{\"step\": 7}", std::make_shared<const std::string>("raster"), 0, {});
    l->Close();
    return l;
  }();
  static Server* server = [] {
    auto* s = new Server;
    s->set_pre_routing_handler([](const httplib::Request& req, httplib::Response&) {
      seen.path = req.path;
      seen.has_for_s = req.has_param("for_s");
      seen.for_s = seen.has_for_s ? req.get_param_value("for_s") : "";
      return httplib::Server::HandlerResponse::Unhandled;
    });
    wildfire::AddLiveRoutes(s, live);
    return s;
  }();
  seen = Seen();
  const std::string request(reinterpret_cast<const char*>(data), size);
  const std::string answer = server->Answer(request);
  if (answer.empty()) return 0;  // httplib answers nothing to what is not a request line
  if (answer.rfind("HTTP/1.1 ", 0) != 0 || answer.size() < 12)
    Bug("not a status line: " + answer.substr(0, 40));
  const int status = std::atoi(answer.substr(9, 3).c_str());
  // The method as the server reads it: the first word of the request line (httplib splits it
  // on spaces and tabs).
  const size_t from = request.find_first_not_of(" \t\r\n");
  const size_t sp = from == std::string::npos ? from : request.find_first_of(" \t", from);
  const std::string method = from == std::string::npos ? "" : request.substr(from, sp - from);
  if (status / 100 == 2 && method != "GET" && method != "HEAD") Bug(method + " succeeded");
  // The for_s the route was given, as httplib parsed the query (seen before routing): an
  // answered stream had a for_s that is a number of seconds in (0, 3600], or none at all.
  if (status == 200 && seen.path == "/events" && seen.has_for_s) {
    const std::string& v = seen.for_s;
    char* e = nullptr;
    const double x = std::strtod(v.c_str(), &e);
    if (v.empty() || std::isspace(static_cast<unsigned char>(v[0])) || *e != '\0' ||
        !(x > 0 && x <= 3600))
      Bug("/events took for_s = " + v);
  }
  return 0;
}
