// DDS Security with Cyclone's real plugins on loopback: `security create` output (files,
// modes, signatures that openssl verifies), a secure local sweep (the default) giving
// the same curves as an insecure one, outsiders (unsecured, or secured by another CA)
// that match nothing of a secure sweep, and a worker identity that access control
// confines to its own role and assignment partition.
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

#include "idl/protocol.h"
#include "tests/integration/sweep_fixture.h"

namespace dpw::testing {
namespace {

using std::chrono::seconds;
namespace fs = std::filesystem;

constexpr const char* kOpenssl = "/usr/bin/openssl";

std::string Spec(const std::string& name, int seeds, int episodes) {
  return "name = \"" + name + "\"\ntask = \"treasure_hunt\"\nseeds = " + std::to_string(seeds) +
         "\nepisodes = " + std::to_string(episodes) +
         "\n[grid]\nlambda = [0.0, 0.25, 0.5]\ninit = [1, 5]\n";
}

std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

mode_t ModeOf(const std::string& path) {
  struct stat st {};
  EXPECT_EQ(stat(path.c_str(), &st), 0) << path;
  return st.st_mode & 07777;
}

class SecurityTest : public SweepFixture {
 protected:
  // Runs `dpw-coordinator security ARGS...`.
  ProcessResult Security(std::vector<std::string> args) {
    args.insert(args.begin(), {DPW_COORDINATOR_BIN, "security"});
    return RunProcess(args, {}, seconds(60));
  }
  // Makes DIR with a coordinator bundle and worker bundle `local` for this test's service.
  std::string MakeBundles(const std::string& name) {
    const std::string dir = dir_ + "/" + name;
    const ProcessResult r = Security({"create", dir, "--service", service_, "--worker", "local"});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return dir;
  }
};

// The probe's report: entity lines and the two totals.
struct ProbeReport {
  std::string text;
  long long matched = -1, samples = -1;
  // Returns "ok", "refused" or "" for the entity of `topic`, `kind`, `partition`.
  std::string Entity(const std::string& topic, const std::string& kind,
                     const std::string& partition) const {
    std::istringstream in(text);
    std::string line;
    const std::string head = "entity " + topic + " " + kind + " " + partition + " ";
    while (std::getline(in, line))
      if (line.rfind(head, 0) == 0) return line.substr(head.size());
    return "";
  }
};

ProbeReport StopProbe(ChildProcess& p) {
  p.Signal(SIGTERM);
  const ProcessResult r = p.Wait(seconds(30));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  ProbeReport rep;
  rep.text = r.out;
  std::istringstream in(r.out);
  std::string key;
  long long v;
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream l(line);
    if (l >> key >> v) {
      if (key == "matched") rep.matched = v;
      if (key == "samples") rep.samples = v;
    }
  }
  return rep;
}

TEST_F(SecurityTest, CreateMakesPrivateBundlesThatOpensslVerifies) {
  const std::string dir = dir_ + "/pki";
  ProcessResult r = Security({"create", dir, "--service", "s1", "--worker", "a", "--days", "30"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* d : {"", "/ca", "/coordinator", "/worker-a"})
    EXPECT_EQ(ModeOf(dir + d), 0700u) << d;
  EXPECT_EQ(ModeOf(dir + "/ca/ca.key"), 0600u);
  for (const char* b : {"/coordinator", "/worker-a"}) {
    const std::string bd = dir + b;
    EXPECT_EQ(ModeOf(bd + "/identity.key"), 0600u) << b;
    for (const char* f :
         {"identity.pem", "ca.pem", "governance.p7s", "permissions.p7s", "bundle.txt"})
      EXPECT_TRUE(fs::exists(bd + "/" + f)) << bd << "/" << f;
    EXPECT_FALSE(fs::exists(bd + "/ca.key")) << "the CA key must never be in a bundle";
    // The bundle alone verifies: its own ca.pem is the trust anchor.
    r = RunProcess({kOpenssl, "verify", "-CAfile", bd + "/ca.pem", bd + "/identity.pem"});
    EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
    r = RunProcess({kOpenssl, "smime", "-verify", "-text", "-CAfile", bd + "/ca.pem", "-in",
                    bd + "/governance.p7s"});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("<enable_join_access_control>true</enable_join_access_control>"),
              std::string::npos);
    EXPECT_NE(r.out.find("<rtps_protection_kind>ENCRYPT</rtps_protection_kind>"),
              std::string::npos);
  }
  // The permissions name the certificate's subject exactly as openssl prints it (RFC 2253),
  // and the service's partitions as the protocol spells them.
  r = RunProcess({kOpenssl, "x509", "-noout", "-subject", "-nameopt", "RFC2253", "-in",
                  dir + "/worker-a/identity.pem"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string subject =
      r.out.substr(r.out.find('=') + 1, r.out.find('\n') - r.out.find('=') - 1);
  EXPECT_EQ(subject, "CN=worker-a,OU=s1,O=dpwsweep");
  r = RunProcess({kOpenssl, "smime", "-verify", "-text", "-CAfile", dir + "/ca/ca.pem", "-in",
                  dir + "/worker-a/permissions.p7s"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("<subject_name>" + subject + "</subject_name>"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("<partition>" + dds::PartitionOf("s1") + "/worker/a:*</partition>"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("<default>DENY</default>"), std::string::npos);
  // A signature by another CA does not verify against this one.
  const std::string other = dir_ + "/other";
  ASSERT_EQ(Security({"create", other}).exit_code, 0);
  r = RunProcess({kOpenssl, "smime", "-verify", "-text", "-CAfile", dir + "/ca/ca.pem", "-in",
                  other + "/coordinator/permissions.p7s"});
  EXPECT_NE(r.exit_code, 0);

  // add-worker: a bundle of the same CA and service; errors are clear.
  r = Security({"add-worker", dir, "b"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = RunProcess(
      {kOpenssl, "verify", "-CAfile", dir + "/ca/ca.pem", dir + "/worker-b/identity.pem"});
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(Slurp(dir + "/worker-b/bundle.txt").find("service = s1"), std::string::npos);
  r = Security({"add-worker", dir, "b"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("exists already"), std::string::npos) << r.err;
  r = Security({"create", dir});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("exists already"), std::string::npos) << r.err;
  r = Security({"create", dir_ + "/bad", "--worker", "a*b"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("'a*b' is not a valid name"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ + "/bad"));
  r = Security({"add-worker", dir_, "c"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("security create"), std::string::npos) << r.err;
}

TEST_F(SecurityTest, BundlesAreCheckedAgainstRoleNameAndService) {
  const std::string dir = MakeBundles("pki");
  // A worker bundle's name and service are the worker's; a different one is an error.
  ProcessResult r = RunProcess({DPW_WORKER_BIN, "--security", dir + "/worker-local", "--name", "b"},
                               Env(), seconds(30));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--name b conflicts with --security"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("worker local"), std::string::npos) << r.err;
  r = RunProcess({DPW_WORKER_BIN, "--service", "elsewhere"},
                 {{"DPW_SECURITY", dir + "/worker-local"}}, seconds(30));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--service elsewhere conflicts"), std::string::npos) << r.err;
  r = RunProcess({DPW_WORKER_BIN, "--security", dir + "/coordinator"}, Env(), seconds(30));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("coordinator's bundle"), std::string::npos) << r.err;
  const std::string spec = WriteSpec(Spec("roles", 1, 10));
  r = RunCoordinator({"sweep", spec, "--security", dir + "/worker-local"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("worker's bundle"), std::string::npos) << r.err;
  r = RunProcess({DPW_WORKER_BIN, "--security", dir + "/worker-local", "--domain", "231"}, Env(),
                 seconds(30));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("domains 0 to 230"), std::string::npos) << r.err;
  r = RunProcess({DPW_COORDINATOR_BIN, "sweep", spec, "--db", db_, "--domain", "231", "--security",
                  dir + "/coordinator", "--local-workers", "0"},
                 Env(), seconds(30));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("domains 0 to 230"), std::string::npos) << r.err;
  r = RunCoordinator({"sweep", spec, "--security", dir + "/ca"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("give a bundle, not the CA"), std::string::npos) << r.err;
}

TEST_F(SecurityTest, LocalSweepIsSecureByDefaultAndMatchesInsecure) {
  const std::string spec = WriteSpec(Spec("local", 3, 150));
  const std::string tmp = dir_ + "/tmp";
  fs::create_directories(tmp);
  // No CYCLONEDDS_URI: the coordinator's own loopback config, hence a local sweep.
  const std::map<std::string, std::string> env = {{"CYCLONEDDS_URI", ""}, {"TMPDIR", tmp}};
  auto run = [&](const std::string& db, std::vector<std::string> extra) {
    std::vector<std::string> args = {DPW_COORDINATOR_BIN,
                                     "sweep",
                                     spec,
                                     "--db",
                                     db,
                                     "--domain",
                                     std::to_string(domain_),
                                     "--verbose",
                                     "--local-workers",
                                     "2"};
    args.insert(args.end(), extra.begin(), extra.end());
    return RunProcess(args, env, seconds(180));
  };
  ProcessResult r = run(db_, {});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("DDS Security: throw-away CA and identities in " + tmp), std::string::npos)
      << r.err;
  EXPECT_EQ(r.err.find("DDS Security is off"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::is_empty(tmp)) << "the throw-away credentials must be deleted at exit";
  ExpectCompleteAndIdentical(spec);

  db_ = dir_ + "/insecure.db";
  r = run(db_, {"--insecure"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err.find("throw-away"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("DDS Security is off"), std::string::npos) << "--insecure was explicit";
  ExpectCompleteAndIdentical(spec);  // both equal in-process runs, so each other
}

TEST_F(SecurityTest, OutsidersMatchNothingAndAWorkerIdentityIsConfined) {
  const std::string pki = MakeBundles("pki");
  const std::string stranger = MakeBundles("stranger");  // another CA, same service
  const std::string domain = std::to_string(domain_);
  // Outsiders join before the sweep: an unsecured participant and one whose identity
  // another CA signed. A worker identity of the right CA is the control: it must match.
  ChildProcess plain({DPW_SECURITY_PROBE_BIN, domain, service_}, {{"DPW_SECURITY", ""}});
  ChildProcess foreign({DPW_SECURITY_PROBE_BIN, domain, service_, stranger + "/worker-local"});
  ChildProcess insider({DPW_SECURITY_PROBE_BIN, domain, service_, pki + "/worker-local"});
  for (ChildProcess* p : {&plain, &foreign, &insider})
    ASSERT_TRUE(p->WaitForStderr("ready", seconds(30)));

  // The sweep waits for a worker until the insider's handshake with the coordinator has
  // completed and one of its endpoints matched (on a loaded machine that takes seconds).
  const std::string spec = WriteSpec(Spec("outsiders", 4, 200));
  std::unique_ptr<ChildProcess> coord =
      Coordinator({"sweep", spec, "--security", pki + "/coordinator", "--local-workers", "0"});
  ASSERT_TRUE(insider.WaitForStderr("first match", seconds(120))) << insider.output().err;
  ChildProcess worker({DPW_WORKER_BIN, "--slots", "2", "--service", service_, "--domain", domain,
                       "--security", pki + "/worker-local"},
                      Env());
  const ProcessResult r = coord->Wait(seconds(180));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  worker.Signal(SIGTERM);
  EXPECT_EQ(worker.Wait(seconds(30)).exit_code, 0);
  ExpectCompleteAndIdentical(spec);

  const std::string part = dds::PartitionOf(service_);
  for (ChildProcess* p : {&plain, &foreign}) {
    const ProbeReport rep = StopProbe(*p);
    SCOPED_TRACE(p == &plain ? "unsecured outsider" : "outsider of another CA");
    EXPECT_EQ(rep.matched, 0) << rep.text;
    EXPECT_EQ(rep.samples, 0) << rep.text;
    if (p == &plain) {  // it tried every reader and writer
      EXPECT_EQ(rep.Entity("dpw_JobAssignment", "reader", part + "/worker/*"), "ok") << rep.text;
    }
  }
  const ProbeReport in = StopProbe(insider);
  EXPECT_GT(in.matched, 0) << "the control probe must match the secure sweep\n" << in.text;
  // A worker may not publish assignments or control, nor read status, nor read another
  // worker's assignments; it may read its own and publish status.
  for (const std::string& p : {part, part + "/worker/*", part + "/worker/other:1:00000000",
                               part + "/worker/local:1:00000000"})
    EXPECT_EQ(in.Entity("dpw_JobAssignment", "writer", p), "refused") << p << "\n" << in.text;
  EXPECT_EQ(in.Entity("dpw_Control", "writer", part), "refused") << in.text;
  EXPECT_EQ(in.Entity("dpw_WorkerStatus", "reader", part), "refused") << in.text;
  EXPECT_EQ(in.Entity("dpw_JobAssignment", "reader", part + "/worker/other:1:00000000"), "refused")
      << in.text;
  EXPECT_EQ(in.Entity("dpw_JobAssignment", "reader", part + "/worker/*"), "refused") << in.text;
  EXPECT_EQ(in.Entity("dpw_JobAssignment", "reader", part + "/worker/local:1:00000000"), "ok")
      << in.text;
  EXPECT_EQ(in.Entity("dpw_Control", "reader", part), "ok") << in.text;
  EXPECT_EQ(in.Entity("dpw_WorkerStatus", "writer", part), "ok") << in.text;
}

}  // namespace
}  // namespace dpw::testing
