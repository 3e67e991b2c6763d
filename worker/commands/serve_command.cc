#include "worker/commands/serve_command.h"

#include <csignal>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include "common/logging.h"
#include "common/quote.h"
#include "common/security/bundle.h"
#include "worker/service/worker_service.h"

namespace dpw {
namespace {

struct ServeArgs {
  WorkerOptions opt;
  std::string service = "default";
  std::string dds_config;
  std::string interface;
  std::vector<std::string> peers;
  bool loopback = false;
  int max_participants = dds::kHubParticipants;
  bool quiet = false, verbose = false;
  std::string security;      // the worker's bundle
  std::string security_xml;  // its Cyclone <Security> section
  CLI::Option *name_opt = nullptr, *service_opt = nullptr;
};

ServeArgs& Args() {
  static ServeArgs a;
  return a;
}

std::atomic<bool> g_stop{false};

extern "C" void OnSignal(int) { g_stop.store(true); }

// With --security: reads the bundle, takes its name and service (a different --name or
// --service is an error) and sets the DDS Security configuration.
Status UseBundle(ServeArgs& a) {
  if (a.security.empty()) return Status::Ok();
  auto b = security::ReadBundle(a.security);
  if (!b.ok()) return Status::InvalidArgument("--security: " + b.status().message());
  if (b->role != security::Role::kWorker)
    return Status::InvalidArgument("--security: " + a.security +
                                   " is the coordinator's bundle; give a worker's");
  if (a.name_opt->count() > 0 && a.opt.name != b->name)
    return Status::InvalidArgument("--name " + a.opt.name + " conflicts with --security " +
                                   a.security + ", which is worker " + b->name + "'s");
  if (a.service_opt->count() > 0 && a.service != b->service)
    return Status::InvalidArgument("--service " + a.service + " conflicts with --security " +
                                   a.security + ", which is for service " + b->service);
  if (a.opt.dds.domain > 230)
    return Status::InvalidArgument("--domain " + std::to_string(a.opt.dds.domain) +
                                   ": DDS Security works on domains 0 to 230 only");
  a.opt.name = b->name;
  a.service = b->service;
  a.security_xml = security::CycloneSecurityXml(*b);
  return Status::Ok();
}

}  // namespace

void AddServeOptions(CLI::App& app) {
  ServeArgs& a = Args();
  a.opt.slots = std::max(1u, std::thread::hardware_concurrency());
  app.add_option("--slots", a.opt.slots, "job slots (threads); default: the number of cores")
      ->check(CLI::Range(1, 1024));
  a.name_opt =
      app.add_option("--name", a.opt.name,
                     "worker name (its id is NAME:PID:RANDOM); default: host name")
          ->check(CLI::Validator(
              [](std::string& v) -> std::string {
                return v.find_first_of("*?\\") == std::string::npos
                           ? std::string()
                           : Quote(v) + " holds * ? or a backslash (DDS partition wildcards)";
              },
              "NAME"));
  a.service_opt = app.add_option("--service", a.service,
                                 "service instance to join (the DDS partition); with --security: "
                                 "the bundle's")
                      ->capture_default_str();
  app.add_option("--security", a.security,
                 "DDS Security: this worker's bundle (a directory made by 'dpw-coordinator "
                 "security create'); its name and service are the default --name and --service")
      ->envname("DPW_SECURITY");
  app.add_option("--domain", a.opt.dds.domain, "DDS domain id")->capture_default_str()->check(CLI::Range(0, 232));
  app.add_option("--dds-config", a.dds_config,
                 "Cyclone DDS configuration (XML text or file://PATH); default: $CYCLONEDDS_URI");
  auto* loopback = app.add_flag("--loopback", a.loopback,
                                "keep DDS on the loopback interface (one-machine use)");
  auto* iface = app.add_option("--interface", a.interface,
                               "bind DDS to this network interface (NAME or ADDR); multicast "
                               "discovery unless --peer is given");
  app.add_option("--peer", a.peers,
                 "with --interface: discover by unicast to this host (ADDR or name; repeat for "
                 "each host, this one included), multicast off")
      ->allow_extra_args(false)
      ->needs(iface);
  iface->excludes(loopback)->excludes(app.get_option("--dds-config"));
  app.add_option("--max-participants", a.max_participants,
                 "with --loopback or --peer: the highest DDS participant index of a "
                 "coordinator (or other non-worker DDS process) on a host; workers take none")
      ->capture_default_str()
      ->check(CLI::Range(2, 1000));
  app.add_option("--chunk-interval", a.opt.chunk_interval_s,
                 "seconds between a running job's curve chunks")
      ->capture_default_str()->check(CLI::PositiveNumber);
  app.add_option("--heartbeat", a.opt.heartbeat,
                 "touch this file about once a second while serving (for health checks)")
      ->envname("DPW_HEARTBEAT");
  app.add_option("--coordinator", a.opt.coordinator_id,
                 "serve this coordinator alone (its id; set by dpw-coordinator for the workers "
                 "it starts, with --coordinator-guid)");
  app.add_option("--coordinator-guid", a.opt.coordinator_guid,
                 "the DDS participant GUID (32 hex digits) of that coordinator: assignments, "
                 "cancels and shutdowns from any other participant are ignored")
      ->check(CLI::Validator(
          [](std::string& v) -> std::string {
            return v.size() == 32 && v.find_first_not_of("0123456789abcdef") == std::string::npos
                       ? std::string()
                       : "must be 32 lowercase hex digits";
          },
          "GUID"));
  app.get_option("--coordinator")->needs(app.get_option("--coordinator-guid"));
  app.get_option("--coordinator-guid")->needs(app.get_option("--coordinator"));
  app.add_flag("--quiet,-q", a.quiet, "log warnings and errors only");
  app.add_flag("--verbose,-v", a.verbose, "log debug messages");
}

int ServeMain() {
  ServeArgs& a = Args();
  SetUpLogging("dpw-worker", a.quiet, a.verbose);
  if (Status s = UseBundle(a); !s.ok()) {
    std::fprintf(stderr, "error: %s\n", s.message().c_str());
    return 2;
  }
  a.opt.dds.partition = dds::PartitionOf(a.service);
  if (!a.dds_config.empty() && a.loopback) {
    std::fprintf(stderr, "error: --dds-config and --loopback are mutually exclusive\n");
    return 2;
  }
  if (!a.interface.empty()) {
    auto xml = dds::InterfaceConfig(a.interface, a.max_participants, a.peers, dds::Role::kWorker);
    if (!xml.ok()) {
      std::fprintf(stderr, "error: %s\n", xml.status().message().c_str());
      return 2;
    }
    a.opt.dds.config = *xml;
  } else {
    a.opt.dds.config =
        a.loopback ? dds::LoopbackConfig(a.max_participants, dds::Role::kWorker) : a.dds_config;
  }
  if (!a.security_xml.empty()) a.opt.dds.config = dds::ConfigWith(a.opt.dds.config, a.security_xml);
  std::signal(SIGTERM, OnSignal);
  std::signal(SIGINT, OnSignal);
  const Status st = ServeWorker(a.opt, g_stop);
  if (!st.ok()) {
    std::fprintf(stderr, "error: %s\n", st.message().c_str());
    return 1;
  }
  return 0;
}

}  // namespace dpw
