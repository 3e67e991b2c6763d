// security_probe: a participant that tries to take part in a service's DDS traffic, for
// the security tests. It creates a reader and a writer of every protocol topic in the
// service's partition and in worker assignment partitions, writes a zero-filled sample
// with each writer every 20 ms and takes every sample its readers get, until SIGTERM.
// Then it prints, one line each: `entity TOPIC reader|writer PARTITION ok|refused`,
// `matched N` (the distinct endpoints of other participants its readers and writers
// matched, checked every 20 ms) and `samples N` (samples received from other
// participants). "ready" on stderr once every entity was tried, "first match" once one of
// its endpoints matched another participant's.
//
// Usage: security_probe DOMAIN SERVICE [BUNDLE]   (BUNDLE: a security bundle to use)
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "common/security/bundle.h"
#include "idl/protocol.h"

namespace {

volatile std::sig_atomic_t g_stop = 0;
extern "C" void OnTerm(int) { g_stop = 1; }

struct Probe {
  std::string topic_name, partition;
  bool writer;
  dpw::dds::Entity group;
  dds_entity_t entity = 0;
};

// Returns whether the endpoint `handle` matched by `entity` (a reader: a publication; a
// writer: a subscription) belongs to a participant other than `self`; false if unknown.
bool Foreign(dds_entity_t entity, bool writer, dds_instance_handle_t handle,
             const dds_guid_t& self) {
  dds_builtintopic_endpoint_t* ep = writer ? dds_get_matched_subscription_data(entity, handle)
                                           : dds_get_matched_publication_data(entity, handle);
  if (!ep) return false;
  const bool foreign = std::memcmp(ep->participant_key.v, self.v, sizeof self.v) != 0;
  dds_builtintopic_free_endpoint(ep);
  return foreign;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: security_probe DOMAIN SERVICE [BUNDLE]\n");
    return 2;
  }
  std::signal(SIGTERM, OnTerm);
  dpw::dds::Options o;
  o.domain = std::atoi(argv[1]);
  o.partition = dpw::dds::PartitionOf(argv[2]);
  o.config = dpw::dds::LoopbackConfig(64);
  if (argc > 3) {
    auto b = dpw::security::ReadBundle(argv[3]);
    if (!b.ok()) {
      std::fprintf(stderr, "error: %s\n", b.status().message().c_str());
      return 2;
    }
    o.config = dpw::dds::ConfigWith(o.config, dpw::security::CycloneSecurityXml(*b));
  }
  dpw::dds::Domain d;
  if (auto s = dpw::dds::CreateDomain(o, &d); !s.ok()) {
    std::fprintf(stderr, "error: %s\n", s.message().c_str());
    return 1;
  }
  struct T {
    const char* name;
    dds_entity_t topic;
  };
  const std::vector<T> topics = {{"dpw_WorkerStatus", d.worker_status.get()},
                                 {"dpw_JobAssignment", d.job_assignment.get()},
                                 {"dpw_CurveChunk", d.curve_chunk.get()},
                                 {"dpw_JobStatus", d.job_status.get()},
                                 {"dpw_Control", d.control.get()}};
  // Assignment partitions: every worker's (a wildcard), one of another worker's, and one
  // of worker `local` (whose bundle the tests give a probe).
  const std::vector<std::string> parts = {o.partition, o.partition + "/worker/*",
                                          o.partition + "/worker/other:1:00000000",
                                          o.partition + "/worker/local:1:00000000"};
  std::vector<Probe> probes;
  for (const T& t : topics)
    for (const std::string& p : parts)
      for (const bool writer : {false, true}) {
        Probe pr{t.name, p, writer, {}, 0};
        auto e = dpw::dds::CreateInPartition(d, t.topic, writer, p, &pr.group);
        pr.entity = e.ok() ? *e : 0;
        probes.push_back(std::move(pr));
      }
  std::fprintf(stderr, "ready\n");
  std::fflush(stderr);
  // Zero-filled samples of every type (bounded strings and empty sequences are valid).
  dpw_idl_WorkerStatus ws{};
  dpw_idl_JobAssignment ja{};
  dpw_idl_CurveChunk cc{};
  dpw_idl_JobStatus js{};
  dpw_idl_Control ct{};
  const void* sample_of[] = {&ws, &ja, &cc, &js, &ct};
  long long samples = 0;
  dds_guid_t self;
  if (dds_get_guid(d.participant.get(), &self) != 0) return 1;
  std::set<std::pair<size_t, dds_instance_handle_t>> matched_foreign;
  std::map<dds_instance_handle_t, bool> foreign_writer;  // by publication handle
  dpw::dds::Entity ws_set(dds_create_waitset(d.participant.get()));
  bool said_first_match = false;
  while (!g_stop) {
    if (!said_first_match && !matched_foreign.empty()) {
      std::fprintf(stderr, "first match\n");
      std::fflush(stderr);
      said_first_match = true;
    }
    dds_waitset_wait(ws_set.get(), nullptr, 0, DDS_MSECS(20));  // the write period
    for (size_t i = 0; i < probes.size(); ++i) {
      Probe& p = probes[i];
      if (p.entity <= 0) continue;
      const size_t ti = i / (parts.size() * 2);
      dds_instance_handle_t handles[64];
      const dds_return_t nm = p.writer ? dds_get_matched_subscriptions(p.entity, handles, 64)
                                       : dds_get_matched_publications(p.entity, handles, 64);
      for (dds_return_t k = 0; k < nm && k < 64; ++k)
        if (Foreign(p.entity, p.writer, handles[k], self)) matched_foreign.insert({i, handles[k]});
      if (p.writer) {
        dds_write(p.entity, sample_of[ti]);
        dds_write_flush(p.entity);
      } else {
        void* buf[16] = {nullptr};
        dds_sample_info_t info[16];
        const dds_return_t n = dds_take(p.entity, buf, info, 16, 16);
        if (n > 0) {
          for (int k = 0; k < n; ++k) {
            const dds_instance_handle_t h = info[k].publication_handle;
            auto it = foreign_writer.find(h);
            if (it == foreign_writer.end())
              it = foreign_writer.emplace(h, Foreign(p.entity, false, h, self)).first;
            samples += info[k].valid_data && it->second ? 1 : 0;
          }
          dds_return_loan(p.entity, buf, n);
        }
      }
    }
  }
  const long long matched = static_cast<long long>(matched_foreign.size());
  for (const Probe& p : probes) {
    std::printf("entity %s %s %s %s\n", p.topic_name.c_str(), p.writer ? "writer" : "reader",
                p.partition.c_str(), p.entity > 0 ? "ok" : "refused");
  }
  std::printf("matched %lld\nsamples %lld\n", matched, samples);
  return 0;
}
