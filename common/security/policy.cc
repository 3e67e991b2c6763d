#include "common/security/policy.h"

#include <initializer_list>

namespace dpw::security {
namespace {

constexpr const char* kHeader = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
constexpr const char* kDomains =
    "<domains><id_range><min>0</min><max>230</max></id_range></domains>";

// Kept in step with idl/protocol.cc (the topic names) and dds::PartitionOf (the
// partition of a service); the security test checks that the two agree.
std::string Partition(const std::string& service) { return "dpwsweep." + service; }

// One <publish> or <subscribe> rule: `topics` in `partition`.
std::string Rule(const char* kind, std::initializer_list<const char*> topics,
                 const std::string& partition) {
  std::string x = std::string("      <") + kind + ">\n        <topics>";
  for (const char* t : topics) x += std::string("<topic>") + t + "</topic>";
  x += "</topics>\n        <partitions><partition>" + partition +
       "</partition></partitions>\n      </" + kind + ">\n";
  return x;
}

}  // namespace

std::string GovernanceXml() {
  return std::string(kHeader) +
         "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\" "
         "xsi:noNamespaceSchemaLocation=\"http://www.omg.org/spec/DDS-SECURITY/20170901/"
         "omg_shared_ca_governance.xsd\">\n"
         "  <domain_access_rules>\n    <domain_rule>\n      " +
         kDomains +
         "\n      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>\n"
         "      <enable_join_access_control>true</enable_join_access_control>\n"
         "      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>\n"
         "      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>\n"
         "      <rtps_protection_kind>ENCRYPT</rtps_protection_kind>\n"
         "      <topic_access_rules>\n        <topic_rule>\n"
         "          <topic_expression>*</topic_expression>\n"
         "          <enable_discovery_protection>true</enable_discovery_protection>\n"
         "          <enable_liveliness_protection>true</enable_liveliness_protection>\n"
         "          <enable_read_access_control>true</enable_read_access_control>\n"
         "          <enable_write_access_control>true</enable_write_access_control>\n"
         "          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>\n"
         "          <data_protection_kind>ENCRYPT</data_protection_kind>\n"
         "        </topic_rule>\n      </topic_access_rules>\n"
         "    </domain_rule>\n  </domain_access_rules>\n</dds>\n";
}

std::string PermissionsXml(Role role, const std::string& subject, const std::string& service,
                           const std::string& worker_name, const std::string& not_before,
                           const std::string& not_after) {
  const std::string part = Partition(service);
  std::string rules;
  if (role == Role::kCoordinator) {
    rules = Rule("publish", {"dpw_JobAssignment"}, part + "/worker/*") +
            Rule("publish", {"dpw_Control"}, part) +
            Rule("subscribe", {"dpw_WorkerStatus", "dpw_CurveChunk", "dpw_JobStatus"}, part);
  } else {
    rules = Rule("subscribe", {"dpw_JobAssignment"}, part + "/worker/" + worker_name + ":*") +
            Rule("subscribe", {"dpw_Control"}, part) +
            Rule("publish", {"dpw_WorkerStatus", "dpw_CurveChunk", "dpw_JobStatus"}, part);
  }
  const std::string grant = role == Role::kCoordinator ? "coordinator" : "worker-" + worker_name;
  return std::string(kHeader) +
         "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\" "
         "xsi:noNamespaceSchemaLocation=\"http://www.omg.org/spec/DDS-SECURITY/20170901/"
         "omg_shared_ca_permissions.xsd\">\n"
         "  <permissions>\n  <grant name=\"" +
         grant + "\">\n    <subject_name>" + subject +
         "</subject_name>\n    <validity><not_before>" + not_before + "</not_before><not_after>" +
         not_after + "</not_after></validity>\n    <allow_rule>\n      " + kDomains + "\n" + rules +
         "    </allow_rule>\n    <default>DENY</default>\n  </grant>\n  </permissions>\n</dds>\n";
}

}  // namespace dpw::security
