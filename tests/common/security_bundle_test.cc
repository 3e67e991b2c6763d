// The security library alone: names, the permissions of each role, bundles read back
// and checked, signatures that verify and tampered ones that do not, throw-away sets.
#include <gtest/gtest.h>
#include <stdlib.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>

#include "common/security/bundle.h"
#include "common/security/ephemeral.h"
#include "common/security/pki.h"

namespace dpw::security {
namespace {

namespace fs = std::filesystem;

class SecurityBundleTest : public ::testing::Test {
 protected:
  void SetUp() override {
    char tmpl[] = "/tmp/dpw-sec-XXXXXX";
    ASSERT_NE(mkdtemp(tmpl), nullptr);
    dir_ = tmpl;
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string dir_;
};

TEST(SecurityNameTest, AcceptsPlainNamesOnly) {
  for (const char* ok : {"a", "gpu-1", "host_2.lab", "A9"})
    EXPECT_TRUE(CheckName("n", ok).ok()) << ok;
  for (const char* bad : {"", "-a", ".a", "a*", "a?", "a:b", "a/b", "a b", "a,b", "a\\b"})
    EXPECT_EQ(CheckName("--worker", bad).code(), Status::Code::kInvalidArgument) << bad;
  EXPECT_NE(CheckName("--worker", "a:b").message().find("--worker 'a:b'"), std::string::npos);
  EXPECT_FALSE(CheckName("n", std::string(65, 'a')).ok());
}

TEST(SecurityPolicyTest, EachRoleGetsItsOwnTopicsAndPartitions) {
  const std::string w = PermissionsXml(Role::kWorker, "CN=worker-a,OU=s,O=dpwsweep", "s", "a",
                                       "2020-01-01T00:00:00", "2030-01-01T00:00:00");
  EXPECT_NE(w.find("<subscribe>\n        <topics><topic>dpw_JobAssignment</topic></topics>\n"
                   "        <partitions><partition>dpwsweep.s/worker/a:*</partition>"),
            std::string::npos)
      << w;
  EXPECT_NE(w.find("<publish>\n        <topics><topic>dpw_WorkerStatus</topic><topic>dpw_CurveChunk"
                   "</topic><topic>dpw_JobStatus</topic></topics>"),
            std::string::npos)
      << w;
  EXPECT_EQ(w.find("<publish>\n        <topics><topic>dpw_JobAssignment"), std::string::npos);
  EXPECT_EQ(w.find("<publish>\n        <topics><topic>dpw_Control"), std::string::npos);
  EXPECT_NE(w.find("<default>DENY</default>"), std::string::npos);
  const std::string c = PermissionsXml(Role::kCoordinator, "CN=coordinator,OU=s,O=dpwsweep", "s",
                                       "", "2020-01-01T00:00:00", "2030-01-01T00:00:00");
  EXPECT_NE(c.find("<publish>\n        <topics><topic>dpw_JobAssignment</topic></topics>\n"
                   "        <partitions><partition>dpwsweep.s/worker/*</partition>"),
            std::string::npos)
      << c;
  EXPECT_NE(c.find("<subscribe>\n        <topics><topic>dpw_WorkerStatus</topic>"),
            std::string::npos);
  const std::string g = GovernanceXml();
  for (const char* must :
       {"<allow_unauthenticated_participants>false", "<enable_join_access_control>true",
        "<rtps_protection_kind>ENCRYPT", "<discovery_protection_kind>ENCRYPT",
        "<data_protection_kind>ENCRYPT", "<metadata_protection_kind>ENCRYPT", "<max>230</max>"})
    EXPECT_NE(g.find(must), std::string::npos) << must;
}

TEST_F(SecurityBundleTest, CreateReadVerifyAndTamper) {
  CreateOptions o;
  o.service = "s";
  o.workers = {"a"};
  o.days = 2;
  const std::string pki = dir_ + "/pki";
  ASSERT_TRUE(CreateSecurityDir(pki, o).ok());
  EXPECT_EQ(CreateSecurityDir(pki, o).code(), Status::Code::kInvalidArgument);
  auto w = ReadBundle(pki + "/worker-a/");
  ASSERT_TRUE(w.ok()) << w.status().message();
  EXPECT_EQ(w->role, Role::kWorker);
  EXPECT_EQ(w->name, "a");
  EXPECT_EQ(w->service, "s");
  EXPECT_EQ(w->dir, pki + "/worker-a");
  auto c = ReadBundle(pki + "/coordinator");
  ASSERT_TRUE(c.ok());
  EXPECT_EQ(c->role, Role::kCoordinator);
  EXPECT_TRUE(VerifyCert(w->ca_cert, w->identity_cert).ok());
  auto text = VerifySmime(w->ca_cert, w->permissions);
  ASSERT_TRUE(text.ok()) << text.status().message();
  EXPECT_NE(text->find("<subject_name>CN=worker-a,OU=s,O=dpwsweep</subject_name>"),
            std::string::npos);
  // The Cyclone section names the plugins and the bundle's files.
  const std::string xml = CycloneSecurityXml(*w);
  EXPECT_NE(xml.find(std::string(kPluginDir) + "/libdds_security_ac.so"), std::string::npos);
  EXPECT_NE(xml.find("<Permissions>file:" + w->permissions + "</Permissions>"), std::string::npos);
  EXPECT_NE(xml.find("<PrivateKey>file:" + w->private_key + "</PrivateKey>"), std::string::npos);

  // A widened partition in the signed text breaks the signature.
  std::string p7;
  {
    std::ifstream in(w->permissions);
    p7.assign(std::istreambuf_iterator<char>(in), {});
  }
  const size_t at = p7.find("/worker/a:*");
  ASSERT_NE(at, std::string::npos);
  p7.replace(at, 11, "/worker/*  ");
  fs::permissions(w->permissions, fs::perms::owner_write, fs::perm_options::add);
  std::ofstream(w->permissions, std::ios::trunc) << p7;
  EXPECT_EQ(VerifySmime(w->ca_cert, w->permissions).status().code(), Status::Code::kCorruption);
  // Another CA's certificate does not verify against this one.
  ASSERT_TRUE(CreateSecurityDir(dir_ + "/other", CreateOptions{}).ok());
  EXPECT_EQ(VerifyCert(pki + "/ca/ca.pem", dir_ + "/other/coordinator/identity.pem").code(),
            Status::Code::kCorruption);

  // Read errors name the problem.
  EXPECT_EQ(ReadBundle(dir_ + "/nope").status().code(), Status::Code::kNotFound);
  EXPECT_NE(ReadBundle(pki + "/ca").status().message().find("not the CA"), std::string::npos);
  fs::remove(pki + "/coordinator/identity.key");
  auto missing = ReadBundle(pki + "/coordinator");
  EXPECT_EQ(missing.status().code(), Status::Code::kNotFound);
  EXPECT_NE(missing.status().message().find("identity.key is missing"), std::string::npos);

  // add-worker: same CA, same service; not twice; not without a CA.
  ASSERT_TRUE(AddWorkerBundle(pki, "b").ok());
  EXPECT_TRUE(VerifyCert(pki + "/ca/ca.pem", pki + "/worker-b/identity.pem").ok());
  auto b = ReadBundle(pki + "/worker-b");
  ASSERT_TRUE(b.ok());
  EXPECT_EQ(b->service, "s");
  EXPECT_EQ(AddWorkerBundle(pki, "b").code(), Status::Code::kInvalidArgument);
  EXPECT_EQ(AddWorkerBundle(pki, "b*").code(), Status::Code::kInvalidArgument);
  EXPECT_EQ(AddWorkerBundle(dir_, "c").code(), Status::Code::kNotFound);
  o.days = 0;
  EXPECT_EQ(CreateSecurityDir(dir_ + "/zero", o).code(), Status::Code::kInvalidArgument);
  EXPECT_FALSE(fs::exists(dir_ + "/zero"));
}

TEST_F(SecurityBundleTest, EphemeralSetIsPrivateHasNoCaKeyAndIsDeleted) {
  setenv("TMPDIR", dir_.c_str(), 1);
  std::string root;
  {
    auto e = EphemeralSecurity::Create("local-1");
    unsetenv("TMPDIR");
    ASSERT_TRUE(e.ok()) << e.status().message();
    root = fs::path((*e)->dir()).parent_path().string();
    EXPECT_EQ(root.rfind(dir_ + "/dpw-security-", 0), 0u) << root;
    struct stat st {};
    ASSERT_EQ(stat(root.c_str(), &st), 0);
    EXPECT_EQ(st.st_mode & 0777, 0700u);
    EXPECT_FALSE(fs::exists((*e)->dir() + "/ca/ca.key"));
    auto w = ReadBundle((*e)->worker_bundle());
    ASSERT_TRUE(w.ok()) << w.status().message();
    EXPECT_EQ(w->name, "local");
    EXPECT_EQ(w->service, "local-1");
    EXPECT_TRUE(ReadBundle((*e)->coordinator_bundle()).ok());
  }
  EXPECT_FALSE(fs::exists(root));
}

}  // namespace
}  // namespace dpw::security
