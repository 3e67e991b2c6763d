// The DDS Security documents of a dpwsweep service (OMG DDS Security 1.1 XML): the
// governance (who may join, what is encrypted) and each role's permissions. Text only.
#pragma once

#include <string>

namespace dpw::security {

// The two roles of a service.
enum class Role { kCoordinator, kWorker };

// Returns the governance document: unauthenticated participants refused, join access
// control on, discovery, liveliness and RTPS messages encrypted, every topic's metadata
// and data encrypted, read and write access control on every topic, on every domain.
std::string GovernanceXml();

// Returns the permissions document granting `subject` (RFC 2253) the rights of `role` in
// service `service` (the partitions of dpw::dds::PartitionOf), valid between the ISO 8601
// times `not_before` and `not_after` (UTC, `YYYY-MM-DDTHH:MM:SS`); everything else is
// denied. The coordinator publishes JobAssignment in every worker's partition and
// Control, and reads WorkerStatus, CurveChunk and JobStatus; worker `worker_name` reads
// JobAssignment only in its own partitions (`SERVICE/worker/NAME:*`) and Control, and
// publishes WorkerStatus, CurveChunk and JobStatus.
std::string PermissionsXml(Role role, const std::string& subject, const std::string& service,
                           const std::string& worker_name, const std::string& not_before,
                           const std::string& not_after);

}  // namespace dpw::security
