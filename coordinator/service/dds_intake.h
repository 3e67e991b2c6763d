// The coordinator's intake of samples: pure conversions from the generated DDS types of
// worker status, curve chunks and job status to common value types. Part of the DDS edge
// (coordinator/service/dds_edge.cc calls them), kept apart so that they can be tested and fuzzed.
#pragma once

#include "coordinator/service/dds_edge.h"
#include "idl/protocol.h"

namespace dpw {

// Returns the chunk `c` carries; episode numbers are filled in from its first episode.
// Reads `c.rows._length` rows; thread-safe.
ChunkIn ChunkFromSample(const dpw_idl_CurveChunk& c);

// Returns the report `s` carries (an unknown state reads as kAccepted). The worker id is
// the sample's: the edge checks it against the writer before trusting it.
EndIn EndFromSample(const dpw_idl_JobStatus& s);

// Returns the announcement `s` carries.
WorkerInfo WorkerFromSample(const dpw_idl_WorkerStatus& s);

}  // namespace dpw
