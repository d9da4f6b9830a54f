// wheelset-server: the gRPC service (wheelset.v1) with its job store. See server/README.md.
#include <grpcpp/ext/proto_server_reflection_plugin.h>
#include <grpcpp/grpcpp.h>
#include <grpcpp/health_check_service_interface.h>
#include <arpa/inet.h>
#include <sqlite3.h>

#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "http_gateway.hpp"
#include "http_static.hpp"
#include "job_manager.hpp"
#include "job_store.hpp"
#include "log.hpp"
#include "server_config.hpp"
#include "server_libraries.hpp"
#include "service.hpp"
#include "users.hpp"
#include "users_command.hpp"
#include "tls_credentials.hpp"
#include "library_versions.hpp"
#include "translate.hpp"
#include "wheelset/case/version.hpp"
#include "wheelset/optimiser/library_versions.hpp"
#include "wheelset/numerics/allocator_tuning.hpp"

namespace {

using namespace wheelset::server;

// Largest request accepted (a BatchEvaluate of kMaxBatchCases cases with overrides fits).
constexpr int kMaxReceiveMessageBytes = 16 * 1024 * 1024;
// After SIGTERM: in-flight calls get this long to finish before they are cancelled.
constexpr auto kShutdownGrace = std::chrono::seconds(5);
// After the grace, cancelled calls stop within milliseconds (numerics/cancellation.hpp); this
// bounds the wait for them to unwind.
constexpr auto kCancelledCallsUnwind = std::chrono::milliseconds(500);
constexpr const char* kServiceName = "wheelset.v1.WheelsetService";

const char* kUsage =
    "usage: wheelset-server --store FILE [--listen HOST:PORT] [--workers N] [--queue N]\n"
    "                       [--tls-cert FILE --tls-key FILE [--tls-client-ca FILE]] [--insecure] [--open]\n"
    "                       [--http HOST:PORT [--dashboard-dir DIR] [--max-http-clients N]]\n"
    "       wheelset-server --config FILE [any option, overriding the file's]\n"
    "\n"
    "  --config FILE     read options from FILE: lines `name = value` or a bare `name` (a flag), name\n"
    "                    a long option below without \"--\"; '#' starts a comment. Options on the\n"
    "                    command line override the file's (installed: /etc/wheelset/server.conf)\n"
    "  --store FILE      SQLite job store (created if absent; WAL mode); required\n"
    "  --listen ADDR     listen address (default 127.0.0.1:50051, loopback; port 0 picks a free\n"
    "                    port, logged as {\"event\":\"listening\",\"port\":N}). An address beyond\n"
    "                    loopback (e.g. 0.0.0.0:50051) needs TLS, or --insecure\n"
    "  --tls-cert FILE   serve TLS with this PEM certificate chain (the server's first) ...\n"
    "  --tls-key FILE    ... and its PEM private key. Both files are re-read every 5 s while the\n"
    "                    server runs: a renewed certificate is served without a restart\n"
    "  --tls-client-ca FILE  mutual TLS: clients must present a certificate signed by a CA of this\n"
    "                    PEM bundle (re-read as well); its subject common name names the user\n"
    "  --insecure        allow plaintext on an address beyond loopback (calls and tokens travel\n"
    "                    unencrypted: only on a network you trust)\n"
    "  --open            allow a store without users on an address beyond loopback (every caller\n"
    "                    is then an admin: add users with 'wheelset-server users add' instead)\n"
    "  --http ADDR       also serve the web dashboard and its JSON API (/api/...) on HOST:PORT (off\n"
    "                    unless given; port 0 picks a free port, logged as\n"
    "                    {\"event\":\"http_listening\",\"port\":N}). The same rules as for --listen:\n"
    "                    beyond loopback it needs TLS or --insecure, and users or --open. Given TLS\n"
    "                    files (--tls-cert, --tls-key) it serves HTTPS with them, even on loopback;\n"
    "                    with a client CA browsers must present a certificate too and still send a\n"
    "                    token. HTTPS reads the files once: a renewed certificate needs a restart.\n"
    "                    Calls go through the service: the same users, roles, budgets and log lines\n"
    "  --dashboard-dir DIR  the dashboard's files (default: the installed ../share/wheelset/dashboard\n"
    "                    beside this program, else the build tree's clients/dashboard/site); when\n"
    "                    missing, / answers 503 and the API still works\n"
    "  --max-http-clients N  HTTP connections served at once, 1..1024 (default 32); each open event\n"
    "                    stream holds one, and WatchJob's --max-watchers bounds the streams too\n"
    "  --workers N       jobs run at once, each in a worker process (default 2)\n"
    "  --worker-dir DIR  where wheelset-job-worker and wheelset-optimise-worker are (default: this\n"
    "                    program's directory, else the installed ../libexec/wheelset beside it)\n"
    "  --queue N         jobs waiting for a worker before RESOURCE_EXHAUSTED (default 16)\n"
    "  --threads N       OpenMP threads per job (default 0 = all cores; a BatchEvaluate runs on one)\n"
    "  --mpi-study CMD   run design-study jobs as CMD followed by the study's options, e.g.\n"
    "                    \"mpirun -np 8 --hostfile hosts build/clients/mpi/wheelset-mpi-study\"\n"
    "                    (its ranks and threads; the evaluation cache is not used for them)\n"
    "  --quick-slots N   quick calls computing at once (Evaluate on a cache miss, BatchEvaluate, the\n"
    "                    analysis RPCs); others wait within their deadline (default 0 = the cores)\n"
    "  --max-watchers N  WatchJob streams at once, RESOURCE_EXHAUSTED beyond (default 64)\n"
    "  --max-call-seconds S      work budget of a quick call, core-seconds (default 30)\n"
    "  --max-job-seconds S       work budget of a job, core-seconds (default 7200)\n"
    "  --max-request-memory-mb M memory one request may need at its peak, MiB (default 4096)\n"
    "  --max-job-result-mb M     a job's stored result, MiB (default 512; a quick call's reply is\n"
    "                    at most 15 MiB, one message). Every request is estimated before any work\n"
    "                    and refused over these (RESOURCE_EXHAUSTED naming the field to change);\n"
    "                    GetModelInfo reports them\n"
    "  --retain-days D   finished jobs are deleted D days after they finished (default 30; at start-up\n"
    "                    and after each job)\n"
    "  --max-store-mb M  while the store (pages in use + WAL) is over M MiB the oldest finished jobs\n"
    "                    are deleted, not those finished in the last 10 minutes (default 4096)\n"
    "  --cache-entries N evaluation-cache entries kept; the least recently used beyond are evicted\n"
    "                    (default 100000, about a kilobyte each)\n"
    "  --store-max-pages N  test hook: SQLite's max_page_count (4 KiB pages) for the store, so that a\n"
    "                    test can fill it as a full disk would (default: SQLite's limit)\n"
    "  --help            this text\n"
    "  --version         the version, git revision, model version and libraries of this program\n"
    "\n"
    "One server per store: FILE.lock is locked (flock) for the server's life; a second server on the\n"
    "store exits 1 naming the holder's pid.\n"
    "Logs one JSON line per RPC, per HTTP request and per job transition on stderr. SIGTERM or\n"
    "SIGINT: health NOT_SERVING (gRPC and /api/health), the dashboard's event streams end, running\n"
    "jobs interrupted (re-runnable), in-flight calls drained, exit 0.\n";

// The long options and whether each takes a value, for --config's lines (server_config.hpp); the
// parser in main() gives each its meaning. --help, --version and --config stay on the command line.
const std::vector<OptionSpec> kOptions = {
    {"store"}, {"listen"}, {"workers"}, {"worker-dir"}, {"queue"}, {"threads"}, {"mpi-study"}, {"quick-slots"},
    {"max-watchers"}, {"max-call-seconds"}, {"max-job-seconds"}, {"max-request-memory-mb"}, {"max-job-result-mb"},
    {"retain-days"}, {"max-store-mb"}, {"cache-entries"}, {"store-max-pages"}, {"tls-cert"}, {"tls-key"},
    {"tls-client-ca"}, {"insecure", false}, {"open", false}, {"http"}, {"dashboard-dir"}, {"max-http-clients"}};

int usageError(const std::string& message) {
  std::cerr << "wheelset-server: " << message << "\n\n" << kUsage;
  return 2;
}

/// An error about an argument: one from a --config file is named by its FILE:LINE.
int usageErrorAt(const std::string& origin, const std::string& message) {
  return usageError(origin.empty() ? message : origin + ": " + message);
}

bool parseInt(const std::string& text, int lo, int hi, int* out) {
  try {
    std::size_t used = 0;
    const long v = std::stol(text, &used);
    if (used != text.size() || v < lo || v > hi) return false;
    *out = static_cast<int>(v);
    return true;
  } catch (...) {
    return false;
  }
}

bool parseNumber(const std::string& text, double lo, double hi, double* out) {
  try {
    std::size_t used = 0;
    const double v = std::stod(text, &used);
    if (used != text.size() || !(v >= lo && v <= hi)) return false;
    *out = v;
    return true;
  } catch (...) {
    return false;
  }
}

// Loopback: a literal 127.x.y.z (not a host name that merely starts with "127."), localhost,
// [::1], or a Unix socket; anything else, a name gRPC would resolve included, is beyond loopback.
bool isLoopback(const std::string& address) {
  if (address.rfind("unix:", 0) == 0) return true;
  const auto colon = address.rfind(':');
  if (colon == std::string::npos) return false;
  const std::string host = address.substr(0, colon);
  if (host == "localhost" || host == "[::1]") return true;
  in_addr v4{};
  return inet_pton(AF_INET, host.c_str(), &v4) == 1 && (ntohl(v4.s_addr) >> 24) == 127;
}

// --http HOST:PORT: host non-empty (an IPv6 literal in brackets, taken without them), port 0..65535.
bool parseHttpAddress(const std::string& address, HttpOptions* out) {
  const auto colon = address.rfind(':');
  if (colon == std::string::npos || colon == 0) return false;
  std::string host = address.substr(0, colon);
  if (host.front() == '[') {
    if (host.size() < 3 || host.back() != ']') return false;
    host = host.substr(1, host.size() - 2);
  } else if (host.find(':') != std::string::npos) {
    return false;  // an IPv6 literal needs its brackets
  }
  constexpr int kMaxPort = 65535;
  if (!parseInt(address.substr(colon + 1), 0, kMaxPort, &out->port)) return false;
  out->host = host;
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  // `wheelset-server users ...`: the store's users, beside a running server (users_command.cpp).
  if (argc >= 2 && std::string(argv[1]) == "users") return usersCommand(argc - 1, argv + 1);
  wheelset::tuneAllocatorForLargeResults();  // large results reuse their pages (allocator_tuning.hpp)
  std::string listen = "127.0.0.1:50051", store_path;
  JobManagerOptions job_options;
  StoreOptions store_options;
  int threads = 0;
  int quick_slots = 0;
  int max_watchers = ServiceOptions{}.max_watchers;
  const ServerLimits defaults = ServerLimits::defaults();
  constexpr double kMiB = 1 << 20;
  double call_seconds = defaults.call.max_cpu_seconds, job_seconds = defaults.job.max_cpu_seconds;
  double request_memory_mb = defaults.job.max_memory_bytes / kMiB, job_result_mb = defaults.job.max_result_bytes / kMiB;
  TlsFiles tls;
  bool insecure = false;  // plaintext beyond loopback allowed
  bool open = false;      // a store without users (every caller an admin) beyond loopback allowed
  std::string http;       // --http HOST:PORT, "" = no dashboard
  std::string http_origin;  // where --http came from (a config file's FILE:LINE, or "")
  HttpOptions http_options;
  bool dashboard_dir_given = false, http_clients_given = false;
  std::vector<Argument> args;
  try {
    args = expandConfig(std::vector<std::string>(argv + 1, argv + argc), kOptions);
  } catch (const ConfigError& e) {
    return usageError(e.what());
  }
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string a = args[i].text;
    // Within this loop an error names the argument's FILE:LINE when it came from --config.
    const auto usageError = [&](const std::string& message) { return usageErrorAt(args[i].origin, message); };
    auto value = [&](std::string* out) {
      if (i + 1 >= args.size()) return false;
      *out = args[++i].text;
      return true;
    };
    std::string v;
    if (a == "--help" || a == "-h") {
      std::cout << kUsage;
      return 0;
    } else if (a == "--version") {
      std::cout << wheelset::versionText("wheelset-server", wheelset::server::serverLibraries());  // as GetModelInfo
      return 0;
    } else if (a == "--listen") {
      if (!value(&listen) || listen.empty()) return usageError("--listen needs HOST:PORT");
    } else if (a == "--store") {
      if (!value(&store_path) || store_path.empty()) return usageError("--store needs a file");
    } else if (a == "--workers") {
      if (!value(&v) || !parseInt(v, 1, 64, &job_options.workers)) return usageError("--workers is 1..64, got '" + v + "'");
    } else if (a == "--queue") {
      if (!value(&v) || !parseInt(v, 0, 100000, &job_options.queue_capacity))
        return usageError("--queue is 0..100000, got '" + v + "'");
    } else if (a == "--worker-dir") {
      if (!value(&job_options.worker_dir) || job_options.worker_dir.empty())
        return usageError("--worker-dir needs a directory");
    } else if (a == "--mpi-study") {
      if (!value(&job_options.mpi_study_command) || job_options.mpi_study_command.empty())
        return usageError("--mpi-study needs a command");
    } else if (a == "--quick-slots") {
      if (!value(&v) || !parseInt(v, 0, 1024, &quick_slots)) return usageError("--quick-slots is 0..1024, got '" + v + "'");
    } else if (a == "--max-watchers") {
      if (!value(&v) || !parseInt(v, 1, 10000, &max_watchers)) return usageError("--max-watchers is 1..10000, got '" + v + "'");
    } else if (a == "--max-call-seconds") {
      if (!value(&v) || !parseNumber(v, 1e-3, 1e7, &call_seconds)) return usageError("--max-call-seconds is 0.001..1e7, got '" + v + "'");
    } else if (a == "--max-job-seconds") {
      if (!value(&v) || !parseNumber(v, 1e-3, 1e9, &job_seconds)) return usageError("--max-job-seconds is 0.001..1e9, got '" + v + "'");
    } else if (a == "--max-request-memory-mb") {
      if (!value(&v) || !parseNumber(v, 1, 1e7, &request_memory_mb))
        return usageError("--max-request-memory-mb is 1..1e7, got '" + v + "'");
    } else if (a == "--max-job-result-mb") {
      // One SQLite value holds it: SQLite's default limit is 1e9 bytes.
      if (!value(&v) || !parseNumber(v, 1, 900, &job_result_mb)) return usageError("--max-job-result-mb is 1..900, got '" + v + "'");
    } else if (a == "--retain-days") {
      double days = 0;
      if (!value(&v) || !parseNumber(v, 1e-3, 36500, &days)) return usageError("--retain-days is 0.001..36500, got '" + v + "'");
      store_options.retain_ms = static_cast<std::int64_t>(days * StoreOptions::kDayMs);
    } else if (a == "--max-store-mb") {
      int mb = 0;
      if (!value(&v) || !parseInt(v, 1, 10000000, &mb)) return usageError("--max-store-mb is 1..10000000, got '" + v + "'");
      store_options.max_store_bytes = mb * StoreOptions::kMiB;
    } else if (a == "--cache-entries") {
      int n = 0;
      if (!value(&v) || !parseInt(v, 1, 100000000, &n)) return usageError("--cache-entries is 1..100000000, got '" + v + "'");
      store_options.cache_entries = n;
    } else if (a == "--store-max-pages") {
      int n = 0;
      if (!value(&v) || !parseInt(v, 1, 2147483647, &n)) return usageError("--store-max-pages is 1..2147483647, got '" + v + "'");
      store_options.max_pages = n;
    } else if (a == "--threads") {
      if (!value(&v) || !parseInt(v, 0, 1024, &threads)) return usageError("--threads is 0..1024, got '" + v + "'");
    } else if (a == "--tls-cert") {
      if (!value(&tls.cert) || tls.cert.empty()) return usageError("--tls-cert needs a PEM certificate file");
    } else if (a == "--tls-key") {
      if (!value(&tls.key) || tls.key.empty()) return usageError("--tls-key needs a PEM private-key file");
    } else if (a == "--tls-client-ca") {
      if (!value(&tls.client_ca) || tls.client_ca.empty()) return usageError("--tls-client-ca needs a PEM CA file");
    } else if (a == "--http") {
      if (!value(&http) || http.empty()) return usageError("--http needs HOST:PORT");
      http_origin = args[i].origin;  // the address is checked after the loop (--help may follow)
    } else if (a == "--dashboard-dir") {
      if (!value(&http_options.dashboard_dir) || http_options.dashboard_dir.empty())
        return usageError("--dashboard-dir needs a directory");
      dashboard_dir_given = http_options.dashboard_dir_given = true;
    } else if (a == "--max-http-clients") {
      if (!value(&v) || !parseInt(v, 1, kMaxHttpClients, &http_options.max_clients))
        return usageError(std::string("--max-http-clients is 1..") + std::to_string(kMaxHttpClients) + ", got '" + v + "'");
      http_clients_given = true;
    } else if (a == "--insecure") {
      insecure = true;
    } else if (a == "--open") {
      open = true;
    } else {
      return usageError("unknown option '" + a + "'");
    }
  }
  if (store_path.empty()) return usageError("--store FILE is required");
  if (const std::string e = checkTlsFiles(tls); !e.empty()) return usageError(e);
  if (!isLoopback(listen) && !tls.enabled() && !insecure)
    return usageError("--listen " + listen + " is beyond loopback: serving there needs TLS (--tls-cert and --tls-key), "
                      "or --insecure to allow plaintext");
  if (!http.empty() && !parseHttpAddress(http, &http_options))
    return usageErrorAt(http_origin, "--http needs HOST:PORT (port 0..65535; an IPv6 address in brackets), got '" + http + "'");
  if (http.empty() && (dashboard_dir_given || http_clients_given))
    return usageError(std::string(dashboard_dir_given ? "--dashboard-dir" : "--max-http-clients") +
                      " applies to the dashboard: give --http HOST:PORT as well");
  if (!http.empty() && !isLoopback(http) && !tls.enabled() && !insecure)
    return usageError("--http " + http + " is beyond loopback: serving there needs TLS (--tls-cert and --tls-key), "
                      "or --insecure to allow plaintext");
  job_options.threads_per_job = threads;

  // Signals are taken by one thread (sigwait); every other thread inherits the blocked mask.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGTERM);
  sigaddset(&signals, SIGINT);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);

  std::unique_ptr<JobStore> store;
  try {
    store = std::make_unique<JobStore>(store_path, store_options);
  } catch (const std::exception& e) {
    std::cerr << "wheelset-server: " << e.what() << "\n";
    return 1;
  }
  logLine({{"event", "store"}, {"store", store_path}, {"schema_version", JobStore::kSchemaVersion},
           {"store_bytes", store->sizeBytes()}, {"cache_entries", store->cacheEntries()},
           {"retain_days", static_cast<double>(store_options.retain_ms) / StoreOptions::kDayMs},
           {"max_store_mb", store_options.max_store_bytes / StoreOptions::kMiB},
           {"max_cache_entries", store_options.cache_entries}, {"max_pages", store_options.max_pages}});
  // A store without users is an open server (every caller an admin): on loopback only, unless told.
  if (!isLoopback(listen) && !open && UserTable(store_path).empty())
    return usageError("--listen " + listen + " is beyond loopback and the store has no users, so every caller would " +
                      "be an admin: add one with 'wheelset-server users add', or give --open");
  if (!http.empty() && !isLoopback(http) && !open && UserTable(store_path).empty())
    return usageError("--http " + http + " is beyond loopback and the store has no users, so every caller would " +
                      "be an admin: add one with 'wheelset-server users add', or give --open");
  const ServerLimits limits = ServerLimits::fromFlags(call_seconds, job_seconds, request_memory_mb, job_result_mb);
  job_options.limits = limits;
  JobManager jobs(*store, job_options);
  const auto interrupted = jobs.recover();
  WheelsetService service(*store, jobs, ServiceOptions{quick_slots, max_watchers, limits});

  grpc::EnableDefaultHealthCheckService(true);
  grpc::reflection::InitProtoReflectionServerBuilderPlugin();
  grpc::ServerBuilder builder;
  int port = 0;
  builder.AddListeningPort(listen, tls.enabled() ? tlsServerCredentials(tls) : grpc::InsecureServerCredentials(), &port);
  builder.SetMaxReceiveMessageSize(kMaxReceiveMessageBytes);
  builder.RegisterService(&service);
  std::unique_ptr<grpc::Server> server = builder.BuildAndStart();
  if (!server || port == 0) {
    logLine({{"event", "error"}, {"message", "cannot listen on " + listen}});
    return 1;
  }
  auto* health = server->GetHealthCheckService();
  health->SetServingStatus(true);
  health->SetServingStatus(kServiceName, true);
  logLine({{"event", "listening"}, {"address", listen}, {"port", port}, {"store", store_path},
           {"model_version", modelVersion()}, {"workers", job_options.workers}, {"queue", job_options.queue_capacity}, {"quick_slots", quick_slots}, {"mpi_study", job_options.mpi_study_command},
           {"users", !service.open()}, {"tls", tls.enabled()}, {"mtls", tls.mutual()},
           {"interrupted_at_start", interrupted}});
  if (tls.enabled())
    logLine({{"event", "tls"}, {"cert", tls.cert}, {"key", tls.key}, {"client_ca", tls.client_ca},
             {"client_certificates", tls.mutual() ? "required and verified" : "not requested"},
             {"reload_seconds", kCertificateRefreshSeconds}});
  if (!isLoopback(listen) && !tls.enabled())
    logLine({{"event", "warning"}, {"message", "plaintext beyond loopback (--insecure): calls travel unencrypted"}});
  if (service.open())
    logLine({{"event", "warning"},
             {"message", "the store has no users: every call is an admin (add one with 'wheelset-server users add')"}});

  // The dashboard and its JSON API, in front of the service's in-process channel.
  std::unique_ptr<HttpGateway> gateway;
  if (!http.empty()) {
    http_options.loopback = isLoopback(http);
    http_options.tls = tls;
    http_options.call_budget = std::chrono::duration<double>(call_seconds);
    if (!dashboard_dir_given) http_options.dashboard_dir = defaultDashboardDir();
    gateway = std::make_unique<HttpGateway>(http_options, server->InProcessChannel(HttpGateway::inProcessArguments()));
    int http_port = 0;
    try {
      http_port = gateway->bind();
    } catch (const std::exception& e) {
      logLine({{"event", "error"}, {"message", e.what()}});
      server->Shutdown(std::chrono::system_clock::now());
      return 1;
    }
    std::error_code ec;
    logLine({{"event", "http_listening"}, {"address", http}, {"port", http_port}, {"tls", tls.enabled()},
             {"dashboard_dir", http_options.dashboard_dir},
             {"dashboard_present", std::filesystem::is_directory(http_options.dashboard_dir, ec)},
             {"max_http_clients", http_options.max_clients}});
    if (!http_options.loopback && !tls.enabled())
      logLine({{"event", "warning"}, {"message", "the dashboard is plaintext beyond loopback (--insecure): tokens travel unencrypted"}});
    gateway->start();
  }

  std::thread signal_thread([&] {
    int sig = 0;
    sigwait(&signals, &sig);
    logLine({{"event", "shutdown"}, {"signal", sig == SIGTERM ? "SIGTERM" : "SIGINT"}});
    health->SetServingStatus(false);
    health->SetServingStatus(kServiceName, false);
    // The dashboard: health NOT_SERVING, no new connections; its event streams end (their
    // watchers answer UNAVAILABLE) and its calls in flight drain with the others below.
    std::thread http_stop;
    if (gateway) {
      gateway->beginShutdown();
      http_stop = std::thread([&] { gateway->stop(); });
    }
    service.beginShutdown();
    jobs.shutdown();  // running jobs interrupted (they stop at their next iteration), workers joined
    // In-flight calls get the grace period to finish (watchers end at their next poll); then the
    // server stops at once, closing idle client connections too (service.hpp, waitIdle).
    const bool idle = service.waitIdle(std::chrono::steady_clock::now() + kShutdownGrace);
    if (!idle) {
      service.cancelInFlight();  // they stop inside their computation and answer UNAVAILABLE
      service.waitIdle(std::chrono::steady_clock::now() + kCancelledCallsUnwind);
    }
    if (http_stop.joinable()) http_stop.join();
    logLine({{"event", "drained"}, {"calls_in_flight_cancelled", !idle}});
    server->Shutdown(std::chrono::system_clock::now());
  });
  server->Wait();
  signal_thread.join();
  logLine({{"event", "stopped"}});
  return 0;
}
