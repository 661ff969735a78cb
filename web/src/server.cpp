#include "eyesim/web/server.hpp"


#include <malloc.h>
#include <sys/socket.h>

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <thread>

#include "errors.hpp"
#include "eyesim/engine/errors.hpp"
#include "routes.hpp"

namespace eyesim::web {

namespace {
// httplib 0.11.4 listens with a backlog of 5: a burst of connections (a browser opening six, a test's
// two hundred) overflows it and clients lose their request. Its socket is protected: this widens the
// backlog of the bound socket (listen() again on a listening socket only updates it).
class HttpServer : public httplib::Server {
 public:
  void widen_backlog() { ::listen(svr_sock_, SOMAXCONN); }
};
// Keeps freed memory in the allocator instead of handing it back to the kernel after every request
// (docs/benchmarks.md, session 7): glibc trims an arena's top once 128 kB are free and serves
// blocks over its (adaptive) mmap threshold from fresh mappings, so each request's frame, PNG and
// zlib buffers were faulted in again page by page — a third of an anatomy frame's CPU on this VM.
// Process-wide by nature; set once, before the workers start. Memory held stays bounded by the
// largest working set each arena has had (a few MB per busy worker).
void keep_freed_memory_mapped() {
  constexpr int kTrimThreshold = 64 << 20, kMmapThreshold = 16 << 20;  // bytes
  mallopt(M_MMAP_THRESHOLD, kMmapThreshold);
  mallopt(M_TRIM_THRESHOLD, kTrimThreshold);
}

}  // namespace

struct Server::Impl {
  ServerOptions options;
  PatientStore store;
  const clinical::PreparedModels models = clinical::prepare_builtin_models();
  RouteContext context{store, models};
  HttpServer http;
  std::atomic<bool> stopping{false}, run_active{false};
  Impl(ServerOptions o)
      : options(std::move(o)),
        store(options.patients_dir.empty() ? PatientStore::default_dir() : options.patients_dir,
              options.patients_dir.empty()) {}
};

Handler guarded(Handler h) {
  return [h = std::move(h)](const httplib::Request& req, httplib::Response& res) {
    try {
      h(req, res);
    } catch (...) {
      send_exception(res, std::current_exception());
    }
  };
}

Server::Server(ServerOptions options) {
  if (!(options.threads >= 1 && options.threads <= 256)) throw InputError("--threads", "must be in [1, 256]");
  keep_freed_memory_mapped();
  impl_ = std::make_unique<Impl>(std::move(options));
  httplib::Server& s = impl_->http;
  // Debian's 0.11.4 (debian-deps.md §3d): Nagle + delayed ACK cost ~26 ms per keep-alive request
  // without nodelay; each idle keep-alive connection pins a worker until its timeout, so many
  // workers and a short timeout; no payload limit unless set.
  s.set_tcp_nodelay(true);
  const int threads = impl_->options.threads;
  s.new_task_queue = [threads] { return new httplib::ThreadPool(static_cast<size_t>(threads)); };
  s.set_keep_alive_timeout(1);
  s.set_keep_alive_max_count(100);
  s.set_read_timeout(10);
  s.set_write_timeout(10);
  s.set_payload_max_length(kMaxBodyBytes);
  s.set_default_headers({{"X-Content-Type-Options", "nosniff"}, {"Cache-Control", "no-store"}});
  s.set_exception_handler([](const httplib::Request&, httplib::Response& res, std::exception_ptr ep) {
    send_exception(res, ep);
  });
  // httplib's own statuses (no route, body too large, unparsable request) get our JSON body;
  // handlers' errors already have one.
  s.set_error_handler(httplib::Server::HandlerWithResponse([](const httplib::Request&, httplib::Response& res) {
    if (!res.body.empty()) return httplib::Server::HandlerResponse::Unhandled;
    send_status_error(res);
    return httplib::Server::HandlerResponse::Handled;
  }));
  add_patient_routes(s, impl_->context);
  add_compute_routes(s, impl_->context);
  add_plan_fit_routes(s, impl_->context);
  add_static_routes(s, impl_->context);
}

Server::~Server() = default;

int Server::bind() {
  const ServerOptions& o = impl_->options;
  if (o.port == 0) {
    const int port = impl_->http.bind_to_any_port(o.host);
    if (port < 0) throw std::runtime_error("cannot bind " + o.host + " to a free port");
    impl_->http.widen_backlog();
    return port;
  }
  if (!impl_->http.bind_to_port(o.host, o.port))
    throw std::runtime_error("cannot bind " + o.host + ":" + std::to_string(o.port) +
                             " (in use? try --port with another number)");
  impl_->http.widen_backlog();
  return o.port;
}

void Server::run() {
  impl_->run_active = true;
  if (!impl_->stopping) impl_->http.listen_after_bind();
  impl_->run_active = false;
}

void Server::stop() {
  impl_->stopping = true;
  // httplib's stop() does nothing until listen_after_bind() has started: wait for it if run() is on its way.
  for (int i = 0; i < 5000 && impl_->run_active && !impl_->http.is_running(); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  impl_->http.stop();
}

const std::string& Server::patients_dir() const { return impl_->store.dir(); }

bool is_loopback_host(const std::string& host) {
  return host == "localhost" || host == "::1" || host.rfind("127.", 0) == 0;
}

}  // namespace eyesim::web
