// ResultsWriter: the sweep lifecycle (notes, tags, deletion; schema 4). What `list`,
// `status` and `delete` read about sweeps is in store_activity.cc.
#include <cstdio>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "coordinator/store/results_writer.h"
#include "coordinator/store/sqlite_handle.h"
#include "coordinator/store/store_impl.h"

namespace dpw {

using store::kOwnMember;

Status ResultsWriter::SetSweepNote(const std::string& name, const std::string& note) {
  Impl& m = *impl_;
  return m.InTransaction([&]() -> Status {
    STORE_ASSIGN_OR_RETURN(u, m.db.Prepare("UPDATE sweeps SET note = ?2 WHERE name = ?1"));
    STORE_RETURN_IF_ERROR(u.BindText(1, name));
    STORE_RETURN_IF_ERROR(note.empty() ? u.BindNull(2) : u.BindText(2, note));
    STORE_RETURN_IF_ERROR(u.Run());
    if (sqlite3_changes(m.db.get()) != 1)
      return Status::NotFound(m.path + ": no sweep named '" + name + "'");
    return Status::Ok();
  });
}

Status ResultsWriter::AddSweepTags(const std::string& name, const std::vector<std::string>& tags) {
  Impl& m = *impl_;
  return m.InTransaction([&]() -> Status {
    STORE_RETURN_IF_ERROR(m.RequireSweep(name));
    STORE_ASSIGN_OR_RETURN(
        ins,
        m.db.Prepare("INSERT INTO sweep_tags(sweep, tag) VALUES (?1, ?2) ON CONFLICT DO NOTHING"));
    for (const auto& t : tags) {
      STORE_RETURN_IF_ERROR(ins.BindText(1, name));
      STORE_RETURN_IF_ERROR(ins.BindText(2, t));
      STORE_RETURN_IF_ERROR(ins.Run());
    }
    return Status::Ok();
  });
}

Status ResultsWriter::RemoveSweepTags(const std::string& name,
                                      const std::vector<std::string>& tags) {
  Impl& m = *impl_;
  return m.InTransaction([&]() -> Status {
    STORE_RETURN_IF_ERROR(m.RequireSweep(name));
    STORE_ASSIGN_OR_RETURN(del,
                           m.db.Prepare("DELETE FROM sweep_tags WHERE sweep = ?1 AND tag = ?2"));
    for (const auto& t : tags) {
      STORE_RETURN_IF_ERROR(del.BindText(1, name));
      STORE_RETURN_IF_ERROR(del.BindText(2, t));
      STORE_RETURN_IF_ERROR(del.Run());
    }
    return Status::Ok();
  });
}

StatusOr<SweepFootprint> ResultsWriter::DeleteSweep(
    const std::string& name, const std::function<Status(const SweepRecord&)>& check) {
  Impl& m = *impl_;
  SweepFootprint removed;
  Status st = m.InTransaction([&]() -> Status {
    STORE_ASSIGN_OR_RETURN(rec, GetSweep(name));
    if (!rec) return Status::NotFound(m.path + ": no sweep named '" + name + "'");
    if (check) STORE_RETURN_IF_ERROR(check(*rec));
    STORE_ASSIGN_OR_RETURN(f, Footprint(name));
    removed = f;
    STORE_RETURN_IF_ERROR(
        m.db.Exec("CREATE TEMP TABLE IF NOT EXISTS dpw_doomed(key INTEGER PRIMARY KEY); "
                  "DELETE FROM temp.dpw_doomed;"));
    const std::string steps[] = {
        std::string("INSERT INTO temp.dpw_doomed(key) SELECT j.key FROM sweep_jobs AS sj JOIN "
                    "jobs AS j ON j.id = sj.job_id WHERE sj.sweep = ?1 AND ") +
            kOwnMember,
        "DELETE FROM curve_rows WHERE job IN (SELECT key FROM temp.dpw_doomed)",
        "DELETE FROM checkpoints WHERE job IN (SELECT key FROM temp.dpw_doomed)",
        "DELETE FROM attempt_failures WHERE job IN (SELECT key FROM temp.dpw_doomed)",
        "DELETE FROM sweep_jobs WHERE sweep = ?1",
        "DELETE FROM jobs WHERE key IN (SELECT key FROM temp.dpw_doomed)",
        "DELETE FROM sweep_tags WHERE sweep = ?1",
        "UPDATE workers SET sweep = NULL WHERE sweep = ?1",
        "DELETE FROM sweep_counts WHERE sweep = ?1",
        "DELETE FROM sweep_worker_done WHERE sweep = ?1",
        "DELETE FROM sweeps WHERE name = ?1",
        "DELETE FROM temp.dpw_doomed",
    };
    for (const auto& sql : steps) {
      STORE_ASSIGN_OR_RETURN(s, m.db.Prepare(sql));
      if (sqlite3_bind_parameter_count(s.get()) > 0) STORE_RETURN_IF_ERROR(s.BindText(1, name));
      STORE_RETURN_IF_ERROR(s.Run());
    }
    return Status::Ok();
  });
  if (!st.ok()) return st;
  m.keys.clear();  // deleted jobs' keys must not be reused for curve rows
  return removed;
}

}  // namespace dpw
