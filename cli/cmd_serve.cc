// mocapdb serve: the read-only HTTP server and its page (spec/http.md).
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "cli/command.h"
#include "presentation/args.h"
#include "server/catalog.h"
#include "server/host_check.h"
#include "server/http_server.h"

namespace mocapdb::cli {
namespace {

constexpr char kUsage[] =
    "usage: mocapdb serve DB [--port P] [--bind ADDR] [--result OUT.bvh]...\n"
    "\n"
    "Serves DB read-only over HTTP: the page at http://ADDR:P/ (motion list,\n"
    "3D skeleton player, phase timeline, queries, selection) and the JSON and\n"
    "binary API of spec/http.md. The database is followed: motions imported or\n"
    "annotated by another process are served from the next request on.\n"
    "Bound to a loopback address, it answers only requests whose Host is\n"
    "127.0.0.1, localhost or [::1] (421 otherwise: DNS rebinding).\n"
    "Prints \"serving DB at http://ADDR:P/\" once it listens; runs until\n"
    "interrupted (SIGINT or SIGTERM).\n"
    "\n"
    "  --port P     TCP port (default 8080; 0 lets the system choose one)\n"
    "  --bind ADDR  the address to listen on (default 127.0.0.1, loopback only;\n"
    "               0.0.0.0 serves every network the machine is on, with no\n"
    "               authentication: a warning says so)\n"
    "  --result OUT.bvh  also show a synthesized motion (mocapdb synthesize) with\n"
    "               its transitions (OUT.bvh.transitions.json) on the timeline;\n"
    "               may be given several times\n"
    "\n"
    "Exit status: 0 after a signal, 1 if DB or a result cannot be read or the\n"
    "address cannot be bound, 2 on a usage error.\n";

int RunServe(const std::vector<std::string>& argv) {
  Args args({}, {"port", "bind", "result"});
  if (auto exit = ParseArgsOrExit("serve", kUsage, argv, &args)) return *exit;
  if (args.positional().size() != 1) return UsageError("serve", "expected DB");
  server::ServerOptions options;
  options.port = 8080;
  options.stop_on_signals = true;
  if (auto text = args.Value("port")) {
    auto port = ParseUnsigned(*text, "--port");
    if (!port.ok()) return UsageError("serve", std::string(port.status().message()));
    if (*port > std::numeric_limits<uint16_t>::max()) {
      return UsageError("serve", "--port must be at most 65535");
    }
    options.port = static_cast<uint16_t>(*port);
  }
  if (auto bind = args.Value("bind")) options.bind = *bind;

  const std::string& path = args.positional()[0];
  auto catalog = server::Catalog::Open(path);
  if (!catalog.ok()) return Fail("serve", catalog.status());
  for (const std::string& result : args.Values("result")) {
    if (Status added = (*catalog)->AddResult(result); !added.ok()) return Fail("serve", added);
  }
  if (!server::IsLoopbackAddress(options.bind)) {
    std::fprintf(stderr,
                 "mocapdb serve: warning: %s is not a loopback address: there is no "
                 "authentication, every client that can reach it reads the whole database\n",
                 options.bind.c_str());
  }
  auto http = server::HttpServer::Listen(catalog->get(), options);
  if (!http.ok()) return Fail("serve", http.status());
  const bool v6 = options.bind.find(':') != std::string::npos;
  std::printf("serving %s at http://%s%s%s:%u/\n", path.c_str(), v6 ? "[" : "",
              options.bind.c_str(), v6 ? "]" : "", static_cast<unsigned>((*http)->port()));
  std::fflush(stdout);
  (*http)->Run();
  return 0;
}

}  // namespace

MOCAPDB_COMMAND(serve, "serve", "serve the database and its viewer page over HTTP", RunServe);

}  // namespace mocapdb::cli
